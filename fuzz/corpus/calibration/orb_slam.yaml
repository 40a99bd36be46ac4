%YAML:1.0
Camera.type: "PinHole"
Camera.fx: 53.5
Camera.fy: 53.9
Camera.cx: 32.0
Camera.cy: 24.0
Camera.k1: 0.02
Camera.k2: -0.1
Camera.p1: 0.0
Camera.p2: 0.0
Camera.k3: 0.0
Camera.width: 64
Camera.height: 48
DepthMapFactor: 5000.0
