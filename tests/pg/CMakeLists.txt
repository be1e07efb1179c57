# The PostgreSQL cluster the tests share (cluster.sh): started before the first test that requires the fixture
# pg_cluster and stopped, its directory removed, after the last.
add_test(NAME pg.cluster.start COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster.sh start ${CYCLO_TEST_PG_DIR})
add_test(NAME pg.cluster.stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster.sh stop ${CYCLO_TEST_PG_DIR})
set_tests_properties(pg.cluster.start PROPERTIES FIXTURES_SETUP pg_cluster TIMEOUT 120)
set_tests_properties(pg.cluster.stop PROPERTIES FIXTURES_CLEANUP pg_cluster TIMEOUT 120)

# The libpq layer (service/src/pg.cc) against the cluster.
cyclo_test(pg_tests PG SOURCES pg_test.cc LIBS cyclo::pg Threads::Threads)
cyclo_test(pg_queue_tests PG SOURCES queue_test.cc LIBS cyclo::service Threads::Threads)
