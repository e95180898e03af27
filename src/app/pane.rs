//! The views the tiles hold ([`Pane`]: their names, the *View* menu's order) and what
//! the user can do to the layout ([`LayoutChange`]): plain data, below the views
//! (`panes/`) and the tiles (`layout.rs`) that use it.

use serde::{Deserialize, Serialize};

use super::live::LiveOptions;

/// A view the tiles can hold (in a lesson's `[view] enlarge` and the saved layout by
/// its lower-case name: `gear`, `stiffness`, `waveform`, `spectrogram`, `spectrum`,
/// `envelope`, `tsa`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pane {
    /// The planetary stage at the shown instant (the gear pass).
    Gear,
    /// Mesh stiffness over the time window (Fig. 3).
    Stiffness,
    /// The sensor signal over the time window (Fig. 7), or the residual.
    Waveform,
    /// The spectrogram of the newest seconds (against speed in a run-up: Campbell).
    Spectrogram,
    /// The spectrum of the newest window (Fig. 8), in Hz or carrier orders.
    Spectrum,
    /// The envelope spectrum (Fig. 9), in Hz or carrier orders.
    Envelope,
    /// The carrier TSA and the planets' separated averages.
    Tsa,
}

impl Pane {
    /// Every view, in the *View* menu's order.
    pub const ALL: [Pane; 7] = [
        Pane::Gear,
        Pane::Stiffness,
        Pane::Waveform,
        Pane::Spectrogram,
        Pane::Spectrum,
        Pane::Envelope,
        Pane::Tsa,
    ];

    /// The tab's title.
    pub fn title(self) -> &'static str {
        match self {
            Pane::Gear => "Gears",
            Pane::Stiffness => "Mesh stiffness",
            Pane::Waveform => "Waveform",
            Pane::Spectrogram => "Spectrogram",
            Pane::Spectrum => "Spectrum",
            Pane::Envelope => "Envelope spectrum",
            Pane::Tsa => "TSA",
        }
    }
}

/// What the user did to the layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutChange {
    /// Show this view alone over the whole area.
    Enlarge(Pane),
    /// Back to the tiles from an enlarged view.
    Restore,
    /// Hide this view (the *View* menu reopens it).
    Close(Pane),
    /// Show this view again where it was.
    Open(Pane),
    /// The default layout, every view where it starts.
    Reset,
}

impl LayoutChange {
    /// The view whose *shown* flag in [`LiveOptions`] this change sets, and to what: the
    /// spectrogram and the TSA are computed only while shown, so their tiles follow
    /// those flags (the control panel's checkboxes and a lesson's views set them too).
    pub fn live_flag(self) -> Option<(Pane, bool)> {
        match self {
            LayoutChange::Close(p) if p.follows_live() => Some((p, false)),
            LayoutChange::Open(p) if p.follows_live() => Some((p, true)),
            _ => None,
        }
    }
}

impl Pane {
    /// Whether the tile is shown exactly while a [`LiveOptions`] flag is on.
    pub fn follows_live(self) -> bool {
        matches!(self, Pane::Spectrogram | Pane::Tsa)
    }

    /// That flag's value in `live` (None: the tile is opened and closed by the user
    /// alone).
    pub fn live_shown(self, live: &LiveOptions) -> Option<bool> {
        match self {
            Pane::Spectrogram => Some(live.spectrogram),
            Pane::Tsa => Some(live.tsa),
            _ => None,
        }
    }
}
