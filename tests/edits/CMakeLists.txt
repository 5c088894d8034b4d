if(TARGET surf2d_edits)
  surf2d_test(edits_tests SOURCES test_edits.cpp test_local_updates.cpp test_one_path.cpp LIBS surf2d_gradmesh surf2d_edits surf2d_test_meshes)
endif()
