# Every built-in scene (scenes/) x the four modes x 3 seeds: 21 simulated sequences, 84 runs.
# Each sequence is the first 20 s of the scene's drive (3 s of it standing still, for the static
# start) at 160x120, so the whole suite takes minutes, not hours, on a 2-core machine; the
# whole-scene figures at 640x480 are in README.md. Run with
#   pgdvio bench --suite bench/suites/sim.yaml --out bench-sim --jobs 2
name: sim
config: ../../config/sim.yaml
modes: [points, mono, planes, full]
seeds: [1, 2, 3]
simulate: {duration: 20, width: 160, height: 120}
sequences:
  - scene: ../../scenes/office.yaml
  - scene: ../../scenes/apartment.yaml
  - scene: ../../scenes/corridor-loop.yaml
  - scene: ../../scenes/twin-rooms.yaml
  - scene: ../../scenes/long-floor.yaml
  - scene: ../../scenes/figure-eight.yaml
  - scene: ../../scenes/figure-eight-handheld.yaml
