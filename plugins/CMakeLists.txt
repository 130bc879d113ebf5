# One MODULE library per block family; each folder holds thin adapters from components/ to the SDK.
servoflow_add_subdirectories()
