//! The FMU's variables: the model's table, built once, looked up by value reference.

use super::model_description::guid_for;
use crate::joints::rotary_model::{RotaryModel, RotaryVariable};
use crate::variables::Kind;
use std::sync::atomic::{AtomicPtr, Ordering};

/// The table, its GUID, and per kind the position of each value reference (a lookup per
/// value of every fmi2Get/Set call: no scan).
pub struct Table {
    pub vars: Vec<RotaryVariable>,
    pub guid: String,
    by_vr: [Vec<Option<usize>>; 3],
}

fn kind_slot(kind: Kind) -> usize {
    match kind {
        Kind::Real => 0,
        Kind::Integer => 1,
        Kind::Boolean => 2,
    }
}

impl Table {
    fn new(vars: Vec<RotaryVariable>) -> Table {
        let guid = guid_for(&vars);
        let mut by_vr: [Vec<Option<usize>>; 3] = Default::default();
        for (k, v) in vars.iter().enumerate() {
            let slots = &mut by_vr[kind_slot(v.kind())];
            let vr = v.vr as usize;
            if slots.len() <= vr {
                slots.resize(vr + 1, None);
            }
            assert!(slots[vr].is_none(), "value reference {vr} used twice in one type");
            slots[vr] = Some(k);
        }
        Table { vars, guid, by_vr }
    }
}

impl std::ops::Deref for Table {
    type Target = [RotaryVariable];
    fn deref(&self) -> &[RotaryVariable] {
        &self.vars
    }
}

/// Every variable, built once (immutable, shared by all instances).
pub static VARIABLES: Variables = Variables { table: AtomicPtr::new(std::ptr::null_mut()) };

/// The lazily built variables table. Unlike a `LazyLock`, it is freed when the shared
/// library is unloaded (`dlclose`, as fmpy does after fmi2FreeInstance) or the process
/// ends, so that loading and unloading the FMU repeatedly leaks nothing.
pub struct Variables {
    table: AtomicPtr<Table>,
}

impl std::ops::Deref for Variables {
    type Target = Table;

    fn deref(&self) -> &Table {
        let current = self.table.load(Ordering::Acquire);
        if !current.is_null() {
            // SAFETY: set below from Box::into_raw, freed only when the library is unloaded.
            return unsafe { &*current };
        }
        let built = Box::into_raw(Box::new(Table::new(RotaryModel::variables())));
        match self.table.compare_exchange(std::ptr::null_mut(), built, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => unsafe { &*built },
            Err(other) => {
                // Another thread was first: use its table, drop ours.
                drop(unsafe { Box::from_raw(built) });
                unsafe { &*other }
            }
        }
    }
}

/// Frees the variables table; the ELF loader runs it at dlclose and at exit. No FMI call
/// can be in progress then (the importer has freed its instances before unloading).
#[cfg(target_os = "linux")]
extern "C" fn free_variables_table() {
    let table = VARIABLES.table.swap(std::ptr::null_mut(), Ordering::AcqRel);
    if !table.is_null() {
        drop(unsafe { Box::from_raw(table) });
    }
}

#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".fini_array")]
static FREE_VARIABLES_TABLE: extern "C" fn() = free_variables_table;

pub fn find(kind: Kind, vr: u32) -> Option<&'static RotaryVariable> {
    let table: &'static Table = &VARIABLES;
    let k = (*table.by_vr[kind_slot(kind)].get(vr as usize)?)?;
    Some(&table.vars[k])
}

/// The FMU's GUID.
pub fn guid() -> &'static str {
    &VARIABLES.guid
}

/// Why `vr` is not a variable of type `type_name`: unknown, or the variable(s) of
/// other types that have this value reference, named.
pub fn unknown_vr(type_name: &str, vr: u32) -> String {
    let others: Vec<String> = VARIABLES
        .iter()
        .filter(|v| v.vr == vr)
        .map(|v| {
            let kind = match v.kind() {
                Kind::Real => "Real",
                Kind::Boolean => "Boolean",
                Kind::Integer => "Integer",
            };
            format!("{kind} '{}'", v.name)
        })
        .collect();
    if others.is_empty() {
        format!("unknown {type_name} value reference {vr}")
    } else {
        let article = if type_name.starts_with(['I', 'a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
        format!("value reference {vr} is not {article} {type_name} variable (it is {}): wrong type", others.join(", "))
    }
}
