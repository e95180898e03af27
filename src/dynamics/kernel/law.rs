//! The contact law as a constant of the step loop: its codes and `by_law!`, which
//! compiles a body once per law.

/// `$body` with the constant `$law` (a `u8`) set to the code of the contact law `$model`
/// ([`LINEAR`], [`SEPARATION`], [`BACKLASH`]): the plain step loop is compiled once per
/// law, so the law's test and the contact iteration's code leave the linear law's step,
/// and the iteration's first pass is inlined into the other laws' (out of line, it cost
/// `separation` ≈ 20 % more time than the linear step; inlined into a step shared by all
/// laws, the linear step ≈ 60 instructions more, callgrind). The sensed loop reads the
/// law at run time ([`ANY_LAW`]).
macro_rules! by_law {
    ($model:expr, $law:ident => $body:expr) => {
        match $model {
            $crate::gearset::ContactModel::Linear => {
                const $law: u8 = $crate::dynamics::kernel::law::LINEAR;
                $body
            }
            $crate::gearset::ContactModel::Separation => {
                const $law: u8 = $crate::dynamics::kernel::law::SEPARATION;
                $body
            }
            $crate::gearset::ContactModel::Backlash => {
                const $law: u8 = $crate::dynamics::kernel::law::BACKLASH;
                $body
            }
        }
    };
}

/// The step loop's code of `ContactModel::Linear` (see `by_law!`).
pub(super) const LINEAR: u8 = 0;
/// The step loop's code of `ContactModel::Separation`.
pub(super) const SEPARATION: u8 = 1;
/// The step loop's code of `ContactModel::Backlash`.
pub(super) const BACKLASH: u8 = 2;
/// The code of a step loop that reads the law at run time and runs the contact iteration
/// out of line: the sensed loop's (compiled once per law, the transfer path's step took
/// ≈ 200 instructions more, callgrind: its vectorisation changed, not its work).
pub(super) const ANY_LAW: u8 = 3;
