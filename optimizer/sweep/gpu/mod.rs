//! The GPU backend (wgpu, WGSL compute kernels under `shaders/`).
