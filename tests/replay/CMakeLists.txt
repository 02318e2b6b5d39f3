glio_module_tests(replay LIBS glio_replay)
