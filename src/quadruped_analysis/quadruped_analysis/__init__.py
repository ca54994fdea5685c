"""What a trial is and what it measured (no rclpy): spec (the trial specification), series, gait_metrics, survival."""
