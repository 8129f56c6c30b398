//! The joints this library serves as FMUs, from the joints' registry. One shared library
//! is packaged as every joint's FMU; fmi2Instantiate picks the joint whose GUID the
//! importer passes (each FMU's modelDescription carries its own), and every later call
//! finds the joint again by the instance's first 8 bytes and runs its body on that joint's
//! `Instance<M>`: a dispatch by magic to generic code, no trait object.

use super::instance::Instance;
use super::types::{Fmi2CallbackLogger, Fmi2Component, Fmi2ComponentEnvironment};
use super::variables::guid_of;
use crate::joints::registry::{self, JointVisitor};
use crate::joints::JointDescriptor;

/// The identifiers and GUIDs of the joints served, for messages.
pub fn served() -> String {
    struct Served(Vec<String>);
    impl JointVisitor for Served {
        type Answer = ();
        fn visit<D: JointDescriptor>(&mut self) -> Option<()> {
            self.0.push(format!("{} {}", D::IDENTIFIER, guid_of::<D>()));
            None
        }
    }
    let mut served = Served(vec![]);
    registry::for_each(&mut served);
    served.0.join(", ")
}

/// A new instance of the joint with this GUID, or None for a GUID of no joint served.
pub fn instantiate(guid: &str, name: String, logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment, logging_on: bool) -> Option<Fmi2Component> {
    struct Instantiate<'a> {
        guid: &'a str,
        name: Option<String>,
        logger: Fmi2CallbackLogger,
        environment: Fmi2ComponentEnvironment,
        logging_on: bool,
    }
    impl JointVisitor for Instantiate<'_> {
        type Answer = Fmi2Component;
        fn visit<D: JointDescriptor>(&mut self) -> Option<Fmi2Component> {
            if self.guid != guid_of::<D>() {
                return None;
            }
            let name = self.name.take().expect("instantiated once");
            Some(Box::into_raw(Box::new(Instance::<D>::new(name, self.logger, self.environment, self.logging_on))) as Fmi2Component)
        }
    }
    registry::find(&mut Instantiate { guid, name: Some(name), logger, environment, logging_on })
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
