set(MULTIGRAIN_TEST_LIBS multigrain::capi multigrain::analytic)
multigrain_test(capi_test_capi unit test_capi.cpp)
