adit_test_dir(map adit_map)
