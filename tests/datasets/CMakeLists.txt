glio_module_tests(datasets LIBS glio_datasets glio_rosbag fmt::fmt)
