//! The FMUs' variables as the FMI layer sees them: each joint's table (its descriptor's,
//! built once, freed at `dlclose`), its GUID, and the words for an unknown reference.

use super::model_description::guid_for;
use crate::joints::registry::{self, JointVisitor};
use crate::joints::JointDescriptor;
use crate::variables::{ValueType, Variable};

pub fn find<M: JointDescriptor>(value_type: ValueType, vr: u32) -> Option<&'static Variable<M, M::Outputs>> {
    M::table().find(value_type, vr)
}

/// The GUID of joint `M`'s FMU (a hash of its modelDescription), computed once.
pub fn guid_of<M: JointDescriptor>() -> &'static str {
    let table = M::table();
    table.guid.get_or_init(|| guid_for::<M>(&table.vars))
}

/// The instantiationToken of joint `M`'s FMI 3.0 FMU (a hash of its modelDescription), computed once.
pub fn instantiation_token_of<M: JointDescriptor>() -> &'static str {
    let table = M::table();
    table.instantiation_token.get_or_init(|| super::model_description3::token_for::<M>(&table.vars))
}

/// Frees the variables tables; the ELF loader runs it at dlclose and at exit. No FMI call
/// can be in progress then (the importer has freed its instances before unloading).
#[cfg(target_os = "linux")]
extern "C" fn free_variables_tables() {
    struct Free;
    impl JointVisitor for Free {
        type Answer = ();
        fn visit<D: JointDescriptor>(&mut self) -> Option<()> {
            D::table().free();
            None
        }
    }
    registry::for_each(&mut Free);
}

#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".fini_array")]
static FREE_VARIABLES_TABLES: extern "C" fn() = free_variables_tables;

/// Why `vr` is not a variable of type `value_type`: unknown, or the variable(s) of
/// other types that have this value reference, named.
pub fn unknown_vr<M: JointDescriptor>(value_type: &str, vr: u32) -> String {
    let others: Vec<String> = M::table().iter().filter(|v| v.vr == vr).map(|v| format!("{} '{}'", v.value_type().name(), v.name)).collect();
    if others.is_empty() {
        format!("unknown {value_type} value reference {vr}")
    } else {
        let article = if value_type.starts_with(['I', 'a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
        format!("value reference {vr} is not {article} {value_type} variable (it is {}): wrong type", others.join(", "))
    }
}
