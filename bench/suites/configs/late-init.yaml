# A forced failure for bench/suites/smoke.yaml: the static initialization waits for 3 s of still
# IMU data, so on a 5 s sequence the estimate starts late and covers under half of it, which the
# paper's rule (and `pgdvio bench`) counts as a failure: "/" in the table.
dataset:
  format: cid_sims
estimator:
  init:
    window: 3.0
