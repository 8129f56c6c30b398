//! The FMUs' variables: each model's table, built once, looked up by value reference.

use super::model::FmuModel;
use super::model_description::guid_for;
use crate::joints::linear_model::LinearModel;
use crate::joints::rotary_model::RotaryModel;
use crate::variables::{Kind, Variable};
use std::sync::atomic::{AtomicPtr, Ordering};

/// A model's table, its GUID, and per kind the position of each value reference (a
/// lookup per value of every fmi2Get/Set call: no scan).
pub struct Table<M: FmuModel> {
    pub vars: Vec<Variable<M, M::Outputs>>,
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

impl<M: FmuModel> Table<M> {
    fn new(vars: Vec<Variable<M, M::Outputs>>) -> Table<M> {
        let guid = guid_for::<M>(&vars);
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

    pub fn find(&self, kind: Kind, vr: u32) -> Option<&Variable<M, M::Outputs>> {
        let k = (*self.by_vr[kind_slot(kind)].get(vr as usize)?)?;
        Some(&self.vars[k])
    }
}

impl<M: FmuModel> std::ops::Deref for Table<M> {
    type Target = [Variable<M, M::Outputs>];
    fn deref(&self) -> &[Variable<M, M::Outputs>] {
        &self.vars
    }
}

/// The rotary joint's variables (WaterJoint.fmu), built once and shared by all instances.
pub static VARIABLES: Variables<RotaryModel> = Variables::new();
/// The linear joint's variables (WaterLinearJoint.fmu).
pub static LINEAR_VARIABLES: Variables<LinearModel> = Variables::new();

/// A lazily built variables table. Unlike a `LazyLock`, it is freed when the shared
/// library is unloaded (`dlclose`, as fmpy does after fmi2FreeInstance) or the process
/// ends, so that loading and unloading the FMU repeatedly leaks nothing.
pub struct Variables<M: FmuModel> {
    table: AtomicPtr<Table<M>>,
}

impl<M: FmuModel> Variables<M> {
    const fn new() -> Self {
        Variables { table: AtomicPtr::new(std::ptr::null_mut()) }
    }

    /// Frees the table (see [`free_variables_tables`]).
    fn free(&self) {
        let table = self.table.swap(std::ptr::null_mut(), Ordering::AcqRel);
        if !table.is_null() {
            drop(unsafe { Box::from_raw(table) });
        }
    }

    #[cold]
    fn build(&self) -> &Table<M> {
        let built = Box::into_raw(Box::new(Table::new(M::variables())));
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

impl<M: FmuModel> std::ops::Deref for Variables<M> {
    type Target = Table<M>;

    // Every variable look-up comes here: the built table's path is inlined, building is not.
    #[inline]
    fn deref(&self) -> &Table<M> {
        let current = self.table.load(Ordering::Acquire);
        if !current.is_null() {
            // SAFETY: set below from Box::into_raw, freed only when the library is unloaded.
            return unsafe { &*current };
        }
        self.build()
    }
}

/// Frees the variables tables; the ELF loader runs it at dlclose and at exit. No FMI call
/// can be in progress then (the importer has freed its instances before unloading).
#[cfg(target_os = "linux")]
extern "C" fn free_variables_tables() {
    VARIABLES.free();
    LINEAR_VARIABLES.free();
}

#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".fini_array")]
static FREE_VARIABLES_TABLES: extern "C" fn() = free_variables_tables;

pub fn find<M: FmuModel>(kind: Kind, vr: u32) -> Option<&'static Variable<M, M::Outputs>> {
    M::table().find(kind, vr)
}

/// WaterJoint.fmu's GUID.
pub fn guid() -> &'static str {
    &VARIABLES.guid
}

/// The GUID of model `M`'s FMU.
pub fn guid_of<M: FmuModel>() -> &'static str {
    &M::table().guid
}

/// Why `vr` is not a variable of type `type_name`: unknown, or the variable(s) of
/// other types that have this value reference, named.
pub fn unknown_vr<M: FmuModel>(type_name: &str, vr: u32) -> String {
    let others: Vec<String> = M::table()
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
