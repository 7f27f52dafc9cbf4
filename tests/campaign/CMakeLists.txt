# The campaign module's statistics against direct computations (framework/campaign/).
pois_add_test(NAME campaign_tests SOURCES statistics_test.cpp LINK pois_framework)
