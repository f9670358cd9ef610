# Benchmarks: the chute flow against LAMMPS, and a bonded block (see bench/README.md).
