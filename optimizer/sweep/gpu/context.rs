//! The wgpu instance, adapter and device, and how their failures become typed errors.

use super::super::backend::{Precision, SweepError};
use std::sync::{Arc, Mutex};

/// A device ready for compute, with what it reported about itself.
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name, backend and type, for reports.
    pub adapter: String,
    /// Whether the adapter is a software rasteriser (lavapipe, llvmpipe, WARP).
    pub software: bool,
    /// The device's limits (the adapter's, requested in full).
    pub limits: wgpu::Limits,
    errors: Arc<Mutex<Vec<String>>>,
}

impl GpuContext {
    /// Opens the best adapter (`WGPU_BACKEND` and friends are honoured) and a device on it,
    /// with SHADER_F64 when `precision` is f64.
    pub fn new(precision: Precision) -> Result<Self, SweepError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| SweepError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let name = format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type);
        let software = info.device_type == wgpu::DeviceType::Cpu;
        let mut features = wgpu::Features::empty();
        if precision == Precision::F64 {
            if !adapter.features().contains(wgpu::Features::SHADER_F64) {
                return Err(SweepError::MissingFeature {
                    adapter: name,
                    feature: "SHADER_F64 (needed for --precision f64)",
                });
            }
            features |= wgpu::Features::SHADER_F64;
        }
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("cabledamp"),
            required_features: features,
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| SweepError::Device(format!("requesting a device on {name}: {e}")))?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            sink.lock().expect("error list").push(e.to_string());
        }));
        Ok(Self {
            device,
            queue,
            adapter: name,
            software,
            limits,
            errors,
        })
    }

    /// Runs `f` inside a validation error scope and turns a captured error into `SweepError`.
    pub fn checked<T>(&self, what: &str, f: impl FnOnce() -> T) -> Result<T, SweepError> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(SweepError::Device(format!("{what}: {e}")));
        }
        self.take_errors(what)?;
        Ok(value)
    }

    /// Fails with any error the device reported outside a scope.
    pub fn take_errors(&self, what: &str) -> Result<(), SweepError> {
        let mut errors = self.errors.lock().expect("error list");
        if errors.is_empty() {
            Ok(())
        } else {
            let all = errors.join("; ");
            errors.clear();
            Err(SweepError::Device(format!("{what}: {all}")))
        }
    }

    /// The first `bytes` of a mappable staging buffer, once the queued work is done.
    pub fn read(&self, buffer: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>, SweepError> {
        let slice = buffer.slice(..bytes);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| SweepError::Device(format!("waiting for the GPU: {e}")))?;
        rx.recv()
            .map_err(|e| SweepError::Device(e.to_string()))?
            .map_err(|e| SweepError::Device(format!("mapping a readback buffer: {e}")))?;
        let data = {
            let view = slice
                .get_mapped_range()
                .map_err(|e| SweepError::Device(format!("reading a readback buffer: {e}")))?;
            view.to_vec()
        };
        buffer.unmap();
        Ok(data)
    }

    /// Largest byte size one storage binding may have.
    pub fn max_binding(&self) -> u64 {
        self.limits
            .max_storage_buffer_binding_size
            .min(self.limits.max_buffer_size)
    }
}
