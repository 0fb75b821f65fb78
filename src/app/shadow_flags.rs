//! The shadow switches of `render` and `view` (part of the rasterizer's flags).

use crate::app::cli::f32_arg;
use crate::error::UserError;
use crate::raster::shadow::{ShadowFilter, ShadowOptions};

#[derive(clap::Args, Debug, Clone)]
pub struct ShadowFlags {
    /// on: each light's `shadows` decides (default: on when the scene has more than one
    /// object); off: no shadow maps at all.
    #[arg(long, default_value = "on", value_name = "on|off", hide_possible_values = true, action = clap::ArgAction::Set, value_parser = clap::builder::BoolishValueParser::new())]
    pub shadows: bool,
    /// How shadow maps are filtered: hard (one comparison), pcf (n×n comparisons), pcss
    /// (penumbrae as wide as an area light casts them).
    #[arg(long, value_enum, default_value = "pcf")]
    pub shadow_filter: ShadowFilter,
    /// Texels along each side of a shadow map.
    #[arg(long, default_value_t = ShadowOptions::default().resolution)]
    pub shadow_resolution: u32,
    /// PCF's kernel width n (n×n comparisons), odd, 1..=9.
    #[arg(long, default_value_t = ShadowOptions::default().kernel)]
    pub shadow_kernel: u32,
    /// Cascades of a directional light's shadow map, 1..=4.
    #[arg(long, default_value_t = ShadowOptions::default().cascades)]
    pub shadow_cascades: u32,
    /// The constant depth bias of the shadow pass (vkCmdSetDepthBias's constant factor).
    #[arg(long, default_value_t = ShadowOptions::default().constant_bias, allow_negative_numbers = true, value_parser = f32_arg)]
    pub shadow_bias: f32,
    /// The slope-scaled depth bias of the shadow pass (vkCmdSetDepthBias's slope factor).
    #[arg(long, default_value_t = ShadowOptions::default().slope_bias, allow_negative_numbers = true, value_parser = f32_arg)]
    pub shadow_slope_bias: f32,
    /// The normal offset, in shadow-map texels.
    #[arg(long, default_value_t = ShadowOptions::default().normal_offset, allow_negative_numbers = true, value_parser = f32_arg)]
    pub shadow_normal_offset: f32,
}

impl ShadowFlags {
    /// The first shadow switch given with another value than its default ("" if none): they
    /// mean nothing to the ray tracer.
    pub fn given(&self) -> &'static str {
        let d = ShadowOptions::default();
        [
            ("--shadows", !self.shadows),
            ("--shadow-filter", self.shadow_filter != d.filter),
            ("--shadow-resolution", self.shadow_resolution != d.resolution),
            ("--shadow-kernel", self.shadow_kernel != d.kernel),
            ("--shadow-cascades", self.shadow_cascades != d.cascades),
            ("--shadow-bias", self.shadow_bias != d.constant_bias),
            ("--shadow-slope-bias", self.shadow_slope_bias != d.slope_bias),
            ("--shadow-normal-offset", self.shadow_normal_offset != d.normal_offset),
        ]
        .iter()
        .find(|(_, on)| *on)
        .map_or("", |(flag, _)| flag)
    }

    /// The checked options (the resolution is checked against the device when the maps are made).
    pub fn options(&self) -> Result<ShadowOptions, UserError> {
        if !(1..=9).contains(&self.shadow_kernel) || self.shadow_kernel % 2 == 0 {
            return Err(UserError::Message(format!("--shadow-kernel must be odd, 1..=9 (got {})", self.shadow_kernel)));
        }
        if !(1..=4).contains(&self.shadow_cascades) {
            return Err(UserError::Message(format!("--shadow-cascades must be 1..=4 (got {})", self.shadow_cascades)));
        }
        let biases = [self.shadow_bias, self.shadow_slope_bias, self.shadow_normal_offset];
        if biases.iter().any(|b| !(b.is_finite() && *b >= 0.0)) {
            return Err(UserError::Message(
                "--shadow-bias, --shadow-slope-bias and --shadow-normal-offset must be finite and not negative".into(),
            ));
        }
        Ok(ShadowOptions {
            enabled: self.shadows,
            filter: self.shadow_filter,
            resolution: self.shadow_resolution,
            kernel: self.shadow_kernel,
            cascades: self.shadow_cascades,
            constant_bias: self.shadow_bias,
            slope_bias: self.shadow_slope_bias,
            normal_offset: self.shadow_normal_offset,
        })
    }
}
