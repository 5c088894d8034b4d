if(TARGET surf2d_viewer)
  # Document (undo/redo, dirty state, drags), script parsing and fold
  # tracking: no OpenGL needed.
  surf2d_test(viewer_document_tests SOURCES test_document.cpp test_fold_tracker.cpp test_tile_grid.cpp LIBS surf2d_viewer)
  # The shading mode's session (viewer/shading_session.h), no OpenGL either.
  surf2d_test(viewer_shading_tests SOURCES test_shading_session.cpp LIBS surf2d_viewer)
  # The Cornsweet mode's session (viewer/cornsweet_session.h), no OpenGL either.
  surf2d_test(viewer_cornsweet_tests SOURCES test_cornsweet_session.cpp LIBS surf2d_viewer)

  # The viewer itself, headless under xvfb-run with Mesa.
  find_program(SURF2D_XVFB_RUN xvfb-run)
  # Under the sanitizers (make test-sanitize): Mesa's GL driver, unloaded when
  # the window closes, leaves 240 bytes in 3 allocations that LeakSanitizer
  # can only attribute to "<unknown module>", so no suppression can name them.
  # Leak checking is off in the processes that open a GL context (ASan and
  # UBSan stay on); the viewer's document, script and shading layers are
  # leak-checked in viewer_document_tests and viewer_shading_tests above.
  set(gl_env "")
  if(SURF2D_SANITIZE)
    set(gl_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  if(SURF2D_XVFB_RUN AND TARGET surf2d-view AND TARGET surf2d)
    surf2d_test(viewer_script_tests SOURCES test_viewer_script.cpp test_viewer_partial.cpp test_viewer_shading.cpp
      test_viewer_cornsweet.cpp
      LIBS surf2d_viewer ENVIRONMENT "${gl_env}")
    target_compile_definitions(viewer_script_tests PRIVATE
      SURF2D_VIEW_EXE="$<TARGET_FILE:surf2d-view>" SURF2D_EXE="$<TARGET_FILE:surf2d>"
      SURF2D_XVFB_RUN="${SURF2D_XVFB_RUN}")
    add_dependencies(viewer_script_tests surf2d-view surf2d)

    # GL failures as GlError, in-process with a real context: the whole
    # binary runs under xvfb-run (one ctest entry).
    find_package(GLEW QUIET)
    find_package(OpenGL QUIET)
    if(TARGET GLEW::GLEW AND TARGET OpenGL::GL)
      add_executable(viewer_gl_tests test_gl_errors.cpp)
      target_link_libraries(viewer_gl_tests PRIVATE surf2d_viewer GLEW::GLEW OpenGL::GL GTest::gtest GTest::gtest_main)
      surf2d_warnings(viewer_gl_tests)
      # Its own X authority file (-f): xvfb-run then makes no temporary folder
      # it could fail to remove (exit 5; viewer_test_util.h).
      add_test(NAME viewer_gl_tests COMMAND ${SURF2D_XVFB_RUN} -a -f ${CMAKE_CURRENT_BINARY_DIR}/viewer_gl_tests.xauth
        $<TARGET_FILE:viewer_gl_tests>)
      set_tests_properties(viewer_gl_tests PROPERTIES TIMEOUT 300)
      if(gl_env)
        set_tests_properties(viewer_gl_tests PROPERTIES ENVIRONMENT "${gl_env}")
      endif()
    endif()

  else()
    message(STATUS "tests/viewer: viewer_script_tests left out (needs xvfb-run, surf2d-view and surf2d)")
  endif()
endif()
