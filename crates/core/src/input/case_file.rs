//! A case file's bytes to its [`Config`], the one way both front-ends read
//! one (the CLI's `aeroplate CMD FILE`, Python's `Model.from_toml`): at most
//! [`READ_LIMIT`] bytes are read, a file above [`MAX_CONFIG_BYTES`] is
//! refused, and its text must be UTF-8. The front-end opens and reads the
//! file (the core does no I/O) and puts the file's name before the error.

use crate::error::{Error, Result};
use crate::input::config::Config;
pub use crate::input::config::MAX_CONFIG_BYTES;

/// The most bytes a front-end reads of a case file: one more than
/// [`MAX_CONFIG_BYTES`], so that a longer file is known to be too long and
/// an endless one (`/dev/zero`) ends at once.
pub const READ_LIMIT: u64 = MAX_CONFIG_BYTES + 1;

/// The text of a case file from the bytes read of it (at most
/// [`READ_LIMIT`]): [`Error::Parse`] when there are more than
/// [`MAX_CONFIG_BYTES`] or they are not UTF-8.
pub fn case_text(bytes: Vec<u8>) -> Result<String> {
    if bytes.len() as u64 > MAX_CONFIG_BYTES {
        return Err(Error::Parse(format!(
            "the file is larger than {} MiB, the limit for a case file",
            MAX_CONFIG_BYTES / (1024 * 1024)
        )));
    }
    String::from_utf8(bytes).map_err(|e| Error::Parse(format!("the file is not UTF-8 text: {e}")))
}

/// The case of a case file's bytes: [`case_text`], then
/// [`Config::from_toml_str`].
pub fn case_config(bytes: Vec<u8>) -> Result<Config> {
    Config::from_toml_str(&case_text(bytes)?)
}

/// A case file that could not be read, as the core's error ([`Error::Parse`]:
/// `cannot read the file: ` and what the system said).
pub fn read_error(e: impl std::fmt::Display) -> Error {
    Error::Parse(format!("cannot read the file: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cap_and_utf8_are_checked_and_a_good_file_parses() {
        let c = case_config(b"[gpl]\npattern = \"O\"\n".to_vec()).unwrap();
        assert_eq!(c, Config::from_toml_str("[gpl]\npattern = \"O\"\n").unwrap());
        assert!(
            matches!(case_text(vec![b' '; MAX_CONFIG_BYTES as usize]), Ok(t) if t.len() == MAX_CONFIG_BYTES as usize)
        );
        assert!(matches!(case_text(vec![b' '; READ_LIMIT as usize]), Err(Error::Parse(_))));
        assert!(matches!(case_text(vec![0xff, 0xfe]), Err(Error::Parse(_))));
    }
}
