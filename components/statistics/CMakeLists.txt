# Parameter distributions for Monte Carlo studies (drawn from the sources' RandomStream) and the
# sample statistics of their results.
servoflow_component_family(DEPS servoflow::sources)
