# Simulated sequences (`pgdvio simulate`): they are CID-SIMS-layout folders whose calibration.yaml
# holds the simulated rig, so nothing is overridden here. Schema: docs/config.md.
dataset:
  format: cid_sims
