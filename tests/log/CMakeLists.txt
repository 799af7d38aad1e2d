# Log layer: CDR layouts of stride's ROS 2 messages, schema text, MCAP writer/reader.
stride_add_test(log_test SOURCES ros_messages_test.cpp LIBS stride_log)
