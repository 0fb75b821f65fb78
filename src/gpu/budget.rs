//! The bounds of `limits` for one device: its image dimension limits, and texture memory within
//! its largest device-local heap (`limits` itself knows nothing of devices).

use crate::limits::{Budget, TextureBudget, MAX_SCENE_TRIANGLES, MAX_TEXTURE_BYTES};
use crate::vk::Device;

impl TextureBudget {
    /// The device's `maxImageDimension2D` / `maxImageDimensionCube`, and [`MAX_TEXTURE_BYTES`]
    /// or half the largest device-local heap if that is less.
    pub fn for_device(device: &Device) -> Self {
        let limits = &device.properties.limits;
        let bytes = MAX_TEXTURE_BYTES.min(device.largest_device_local_heap() / 2);
        Self::new(limits.max_image_dimension2_d, limits.max_image_dimension_cube, bytes)
    }
}

impl Budget {
    pub fn for_device(device: &Device) -> Self {
        Self { textures: TextureBudget::for_device(device), triangles: MAX_SCENE_TRIANGLES }
    }
}
