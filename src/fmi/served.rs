//! The joints this library serves as FMUs, from the joints' registry. One shared library
//! is packaged as every joint's FMU; fmi2Instantiate picks the joint whose GUID the
//! importer passes (each FMU's modelDescription carries its own), and every later call
//! finds the joint again by the instance's first 8 bytes and runs its body on that joint's
//! `Instance<M>`: a dispatch by magic to generic code, no trait object.

use super::instance::Instance;
use super::logging::Callback;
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
/// the standard of `logger`), or None for a token of no joint served.
pub fn instantiate(token: &str, name: String, logger: Callback, environment: Fmi2ComponentEnvironment, logging_on: bool) -> Option<Fmi2Component> {
    struct Instantiate<'a> {
        token: &'a str,
        name: Option<String>,
        logger: Callback,
        environment: Fmi2ComponentEnvironment,
        logging_on: bool,
    }
    impl JointVisitor for Instantiate<'_> {
        type Answer = Fmi2Component;
        fn visit<D: JointDescriptor>(&mut self) -> Option<Fmi2Component> {
            let standard = match self.logger {
                Callback::Fmi2(_) => Standard::Fmi2,
                Callback::Fmi3(_) => Standard::Fmi3,
            };
            if self.token != token_of::<D>(standard) {
                return None;
            }
            let name = self.name.take().expect("instantiated once");
            Some(Box::into_raw(Box::new(Instance::<D>::new(name, self.logger, self.environment, self.logging_on))) as Fmi2Component)
        }
    }
    registry::find(&mut Instantiate { token, name: Some(name), logger, environment, logging_on })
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
