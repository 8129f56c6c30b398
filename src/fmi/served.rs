//! The joints this library serves as FMUs, from the joints' registry. One shared library
//! is packaged as every joint's FMU; fmi2Instantiate picks the joint whose GUID the
//! importer passes (each FMU's modelDescription carries its own), and every later call
//! finds the joint again by the instance's first 8 bytes and runs its body on that joint's
//! `Instance<M>`: a dispatch by magic to generic code, no trait object.

use super::instance::Instance;
use super::logging::Callback;
use super::model_description;
use super::state_machine::Standard;
use super::types::{Fmi2Component, Fmi2ComponentEnvironment};
use super::variables::{guid_of, instantiation_token_of};
use crate::joints::registry::{self, JointVisitor};
use crate::joints::JointDescriptor;

/// Joint `M`'s FMU's GUID (FMI 2.0) or instantiationToken (FMI 3.0): each standard's FMU has its own.
pub fn token_of<M: JointDescriptor>(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => guid_of::<M>(),
        Standard::Fmi3 => instantiation_token_of::<M>(),
    }
}

/// The identifiers and tokens of the joints served through `standard`, for messages.
pub fn served(standard: Standard) -> String {
    struct Served(Standard, Vec<String>);
    impl JointVisitor for Served {
        type Answer = ();
        fn visit<D: JointDescriptor>(&mut self) -> Option<()> {
            self.1.push(format!("{} {}", D::IDENTIFIER, token_of::<D>(self.0)));
            None
        }
    }
    let mut served = Served(standard, vec![]);
    registry::for_each(&mut served);
    served.1.join(", ")
}

/// A new instance of the joint with this GUID (FMI 2.0) or instantiation token (FMI 3.0,
/// the standard of `logger`), or None for a token of no joint served. A calibrated FMI 2.0
/// FMU's GUID is that of its description, which starts at `calibration`'s values (its
/// resources/calibration.ssv): the joint whose model with them has that GUID serves it.
pub fn instantiate(
    token: &str,
    name: String,
    logger: Callback,
    environment: Fmi2ComponentEnvironment,
    logging_on: bool,
    calibration: Option<&[(String, f64)]>,
) -> Option<Fmi2Component> {
    struct Instantiate<'a> {
        token: &'a str,
        name: Option<String>,
        logger: Callback,
        environment: Fmi2ComponentEnvironment,
        logging_on: bool,
        calibration: Option<&'a [(String, f64)]>,
    }
    impl Instantiate<'_> {
        /// This joint's model with the calibration's values, if every name is its and in range.
        fn calibrated<D: JointDescriptor>(&self) -> Option<D> {
            let mut model = D::default();
            for (name, value) in self.calibration? {
                model.set(name, *value).ok()?;
            }
            (model_description::xml_starting_at(&model).1 == self.token).then_some(model)
        }
    }
    impl JointVisitor for Instantiate<'_> {
        type Answer = Fmi2Component;
        fn visit<D: JointDescriptor>(&mut self) -> Option<Fmi2Component> {
            let standard = match self.logger {
                Callback::Fmi2(_) => Standard::Fmi2,
                Callback::Fmi3(_) => Standard::Fmi3,
            };
            let start = match standard {
                _ if self.token == token_of::<D>(standard) => D::default(),
                Standard::Fmi2 => self.calibrated::<D>()?,
                Standard::Fmi3 => return None,
            };
            let name = self.name.take().expect("instantiated once");
            Some(Box::into_raw(Box::new(Instance::<D>::new(name, self.logger, self.environment, self.logging_on, start))) as Fmi2Component)
        }
    }
    registry::find(&mut Instantiate { token, name: Some(name), logger, environment, logging_on, calibration })
}

/// The parameter set of a calibrated FMU in `resource_location` (a `file:` URI of its
/// resources/ folder), if it has one; Err when it is there but cannot be read.
pub fn calibration_in(resource_location: &str) -> Result<Option<Vec<(String, f64)>>, String> {
    let Some(dir) = path_of_file_uri(resource_location) else { return Ok(None) };
    let file = dir.join(crate::ssv::CALIBRATION_FILE);
    match std::fs::read_to_string(&file) {
        Ok(text) => crate::ssv::read(&text).map(Some).map_err(|e| format!("{}: {e}", file.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("{}: {e}", file.display())),
    }
}

/// The local path of a `file:` URI (`file:///a/b`, `file:/a/b`, `file://localhost/a/b`),
/// percent-escapes decoded; None for another scheme or host.
fn path_of_file_uri(uri: &str) -> Option<std::path::PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = match rest.strip_prefix("//") {
        Some(authority) => authority.strip_prefix("localhost").unwrap_or(authority).strip_prefix('/').map(|p| format!("/{p}"))?,
        None => rest.to_string(),
    };
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' && k + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[k + 1..k + 3]).ok()?;
            decoded.push(u8::from_str_radix(hex, 16).ok()?);
            k += 3;
        } else {
            decoded.push(bytes[k]);
            k += 1;
        }
    }
    use std::os::unix::ffi::OsStringExt;
    Some(std::path::PathBuf::from(std::ffi::OsString::from_vec(decoded)))
}

/// The first 8 bytes of a component, or None for NULL.
///
/// # Safety
/// A non-NULL `c` points to at least 8 readable bytes (the FMI contract: a component
/// returned by fmi2Instantiate and not yet freed).
pub unsafe fn magic_of(c: Fmi2Component) -> Option<u64> {
    // SAFETY: the caller's contract; Instance is repr(C) with its magic first.
    (!c.is_null()).then(|| unsafe { *(c as *const u64) })
}
