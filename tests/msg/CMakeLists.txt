# Message layer: CDR layouts of stride's ROS 2 messages, schema text, the schema-driven decoder.
stride_add_test(msg_test SOURCES ros_messages_test.cpp msg_flatten_test.cpp LIBS stride_msg)
