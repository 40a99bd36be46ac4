# The smoke suite: seconds of work, for tests (tests/suite). 5 s of the office scene at 160x120
# (3 s of it standing still), points and planes, 3 seeds; and the same sequence with a
# configuration that starts the filter too late, a forced failure shown as "/".
name: smoke
config: ../../config/sim.yaml
modes: [points, planes]
seeds: [1, 2, 3]
simulate: {duration: 5, width: 160, height: 120}
sequences:
  - scene: ../../scenes/office.yaml
  - name: office-late-init
    scene: ../../scenes/office.yaml
    config: configs/late-init.yaml
