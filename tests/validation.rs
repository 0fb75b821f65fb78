//! The validation plumbing itself: an error provoked on purpose is counted, and so is an object
//! left alive at teardown. Without these, "zero validation errors" elsewhere would prove nothing.

mod common;

use ashlar::vk::guard::Destroy;
use ashlar::vk::types as vk;
use ashlar::vk::{sync, Buffer};
use gpu_allocator::MemoryLocation;

#[test]
fn a_provoked_validation_error_is_counted() {
    let (device, counters) = common::validated_device();
    assert_eq!(counters.errors(), 0);
    // VUID-VkBufferCreateInfo-size-00912: size must be greater than 0.
    let usage = vk::BufferUsageFlags::UNIFORM_BUFFER;
    if let Ok(buffer) = Buffer::new(&device, "empty", 0, usage, MemoryLocation::CpuToGpu) {
        // SAFETY: nothing used it.
        unsafe { buffer.destroy(&device) };
    }
    assert!(counters.errors() >= 1, "the invalid vkCreateBuffer was not reported");
}

#[test]
fn an_object_left_alive_at_teardown_is_counted() {
    let (device, counters) = common::validated_device();
    let _leaked = sync::semaphore(&device, "leaked on purpose").unwrap();
    assert_eq!(counters.errors(), 0);
    drop(device);
    assert!(counters.errors() >= 1, "the leaked semaphore was not reported at vkDestroyDevice");
}

#[test]
fn a_clean_device_lifetime_reports_nothing() {
    let (device, counters) = common::validated_device();
    drop(device);
    assert_eq!(counters.errors(), 0);
    assert_eq!(counters.warnings(), 0);
}
