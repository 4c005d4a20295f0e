adit_test_dir(io adit_io)
