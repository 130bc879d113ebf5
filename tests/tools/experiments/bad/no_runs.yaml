# expect: no_runs.yaml:3:1: error: key 'graph': missing: the graph file the runs are made of
# expect: no_runs.yaml:3:1: error: key 'runs': missing: a list of runs
experiment: no_runs
