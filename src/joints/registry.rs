//! The registry: every joint the crate serves, one line each. The FMI layer (which model an
//! instance is), `simulate`, `api` (which joint a preset is), `package` (every FMU) and the
//! CLI's help go through it; none of them names a joint.

/// Expands `$callback!($($args)* ; Descriptor, ...)` over the registered joints' descriptors,
/// in order (the first is the default joint): for code that needs each joint's type, as the
/// FMI layer's dispatch by instance magic does.
#[macro_export]
macro_rules! each_joint {
    ($callback:ident ! ( $($args:tt)* )) => {
        $callback!($($args)* ; $crate::joints::rotary_model::RotaryModel, $crate::joints::linear_model::LinearModel, $crate::joints::eha_model::EhaModel)
    };
}

/// Something done with each joint's descriptor in turn, until one gives an answer.
pub trait JointVisitor {
    type Answer;
    fn visit<D: super::JointDescriptor>(&mut self) -> Option<Self::Answer>;
}

/// `$visitor.visit::<D>()` for each joint `D` of an [`each_joint!`] expansion, returning the
/// first answer: for the registry's visitor and for visitors of what a joint adds above
/// `joints` (its rig bench), which the same list serves.
#[macro_export]
macro_rules! visit_each_joint {
    ($visitor:expr ; $($descriptor:ty),*) => {{
        let visitor = $visitor;
        $(if let Some(answer) = visitor.visit::<$descriptor>() {
            return Some(answer);
        })*
        None
    }};
}

/// The first answer of `visitor` over the registered joints, in order.
pub fn find<V: JointVisitor>(visitor: &mut V) -> Option<V::Answer> {
    crate::each_joint!(visit_each_joint!(visitor))
}

/// `visit` over every joint, for its effect: (unit answers are never an answer).
pub fn for_each<V: JointVisitor<Answer = ()>>(visitor: &mut V) {
    struct Every<'a, V>(&'a mut V);
    impl<V: JointVisitor<Answer = ()>> JointVisitor for Every<'_, V> {
        type Answer = std::convert::Infallible;
        fn visit<D: super::JointDescriptor>(&mut self) -> Option<Self::Answer> {
            self.0.visit::<D>();
            None
        }
    }
    let _ = find(&mut Every(visitor));
}

/// Every joint's presets, in registry order.
pub fn all_presets() -> Vec<&'static str> {
    struct Presets(Vec<&'static str>);
    impl JointVisitor for Presets {
        type Answer = ();
        fn visit<D: super::JointDescriptor>(&mut self) -> Option<()> {
            self.0.extend(D::PRESETS);
            None
        }
    }
    let mut presets = Presets(vec![]);
    for_each(&mut presets);
    presets.0
}
