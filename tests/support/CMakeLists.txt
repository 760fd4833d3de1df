# cs_test_support: header-only helpers shared by the test binaries (cs_test links it):
#   support/error_of.h   ErrorOf(fn): the counterswarm::Error message a callable throws
#   support/temp_dir.h   TempDir: a fresh per-test directory, Write(name, text)
#   support/random_floats.h  RandomFloats(n, seed, scale): reproducible normal floats
add_library(cs_test_support INTERFACE)
target_include_directories(cs_test_support INTERFACE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(cs_test_support INTERFACE cs_common GTest::gtest)

# cs_test_allocation_counter: support/allocation_counter.h's AllocationCount() and the
# counting replacement of the global operator new/delete it reads. An OBJECT library, so the
# replacement is linked into every test that lists it (an archive member could be skipped).
add_library(cs_test_allocation_counter OBJECT allocation_counter.cc)
target_include_directories(cs_test_allocation_counter PUBLIC ${CMAKE_SOURCE_DIR}/tests)
cs_warnings(cs_test_allocation_counter)
