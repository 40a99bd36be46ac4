pgdvio_add_test(test_state SOURCES test_state.cpp LIBS pgdvio::state)
