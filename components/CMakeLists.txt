# Each folder here is one family of pure algorithms (Eigen + std, no DDS, no YAML, no runtime).
servoflow_add_subdirectories()
