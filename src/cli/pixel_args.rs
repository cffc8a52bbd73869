//! The `--pixel-convention` flag, one struct flattened into every command
//! that reads or writes pixel coordinates (`import`, `export`).

use debristrack::io::pixel_convention::PixelConvention;

/// The pixel convention of the pixel coordinates a command reads or writes.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct PixelConventionArgs {
    /// Pixel convention of the pixel logs: `corner` (origin at the top-left
    /// pixel's outer corner, centres at half-integers: debristrack's own),
    /// `opencv` (centre of the top-left pixel at 0,0) or `matlab` (1-based,
    /// centre of the top-left pixel at 1,1, as DLTdv8); y down in all
    /// three. Default: corner (e.g. --pixel-convention opencv).
    #[arg(long, value_name = "C", default_value = "corner", value_parser = parse_convention)]
    pub pixel_convention: PixelConvention,
}

/// Parse a convention name.
fn parse_convention(text: &str) -> Result<PixelConvention, String> {
    text.parse()
}

pub use debristrack::io::pixel_convention::convention_comment;
