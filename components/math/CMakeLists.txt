# Memoryless and small stateful signal operations (limits, quantisation, gains) on channel
# vectors of up to kMaxChannels entries.
servoflow_component_family()
