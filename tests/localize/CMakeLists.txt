adit_test_dir(localize adit_localize)
