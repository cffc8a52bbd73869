//! The `--pixel-convention` flag: [`PixelConventionArgs`] for the commands
//! that write pixel coordinates (`detect-object`, `detect-grid`, `import`),
//! [`LogConventionArgs`] for those that read pixel logs (`track`, `export`),
//! where a log's own declaration is the default.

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

/// The pixel convention of the pixel logs a command reads (`track`,
/// `export`).
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct LogConventionArgs {
    /// Pixel convention of the pixel logs read: `corner`, `opencv` or
    /// `matlab` (see detect-object --help). Default: the one each log
    /// declares on its first line (`# pixel convention: matlab`, as import
    /// and detect-object --pixel-convention write it), else corner. A log
    /// that declares another convention than this flag is an error (exit 2).
    #[arg(long, value_name = "C", value_parser = parse_convention)]
    pub pixel_convention: Option<PixelConvention>,
}

/// Parse a convention name.
fn parse_convention(text: &str) -> Result<PixelConvention, String> {
    text.parse()
}

pub use debristrack::io::pixel_convention::convention_comment;
