# three waypoints 1 m apart (m, from the start): tetrabot steer --waypoints
- [1, 0]
- [1, 1]
- [0, 1]
