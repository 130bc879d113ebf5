# expect: study_plot_without_study.yaml:10:37: error: key 'plots.b.topic': unknown key in a box plot; valid: name, kind, title, metric, runs, ylabel, unit
# expect: study_plot_without_study.yaml:10:21: error: key 'plots.b.kind': box plots draw a study's runs: the file needs a sweep: or monte_carlo: section
experiment: bad_study_plot
graph: ../../graphs/cosines.yaml
runs:
  - {name: a}
metrics:
  - {name: m, topic: /cos/measured, kind: max_abs, field: position.0}
plots:
  - {name: b, kind: box, metric: m, topic: /cos/measured}
