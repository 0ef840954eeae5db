"""kpe's fuzz harness (tools/fuzz_inputs.py is its entry point).

runner: one kpe run under limits, measured and judged; flips: byte flips and
truncations; text: hostile text pieces; h5edit: HDF5 edits with h5py;
kinds/: one module per input kind, each with its seeds, structure
generators and the kpe commands a mutant goes through.
"""
