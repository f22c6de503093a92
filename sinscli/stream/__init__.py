"""Streaming output of an integration: compiled passes that turn a method's raw attitude
history into the attitude table's columns, chunk by chunk, without (K, …) temporaries."""
