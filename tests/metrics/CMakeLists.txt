glio_module_tests(metrics LIBS glio_metrics)
