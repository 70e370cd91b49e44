"""The deployed controller: exports of the discrete-time controller as C and Rust."""
