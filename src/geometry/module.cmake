# The volume sampler and the mesh inside test run their per-point loops with OpenMP.
target_link_libraries(pba_geometry PUBLIC OpenMP::OpenMP_CXX)
