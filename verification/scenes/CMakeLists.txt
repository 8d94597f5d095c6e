set(MULTIGRAIN_TEST_LIBS multigrain::scenes multigrain::solver multigrain::analytic)
multigrain_test(scenes_test_settling_diagnostics unit test_settling_diagnostics.cpp)
