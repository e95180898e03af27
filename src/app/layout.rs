//! The tiles the views sit in (egui_tiles, as the Rerun viewer lays out its views): each
//! view a tab that can be dragged to another place, enlarged to the whole area and
//! restored, closed and reopened from the *View* menu; the layout is saved between
//! sessions by the window ([`Layout`] is serde) and *Reset layout* brings back
//! [`Layout::default`].

use egui_tiles::{
    Behavior, Container, Linear, LinearDir, SimplificationOptions, Tile, TileId, Tiles, Tree,
    UiResponse,
};
use serde::{Deserialize, Serialize};

use super::live::LiveOptions;
use super::pane::{LayoutChange, Pane};
use super::panes::{self, Caches};
use super::request::{Request, Requests};
use super::state::State;

/// The tiles and the view enlarged, if one is.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Layout {
    tree: Tree<Pane>,
    enlarged: Option<Pane>,
}

impl Default for Layout {
    /// The gears on the left (42 % of the width), the time plots and the spectra stacked
    /// on the right; the spectrogram and the TSA in the stack, hidden until switched on.
    fn default() -> Self {
        let mut tiles = Tiles::default();
        let tab = |tiles: &mut Tiles<Pane>, p| {
            let pane = tiles.insert_pane(p);
            tiles.insert_tab_tile(vec![pane])
        };
        let gear = tab(&mut tiles, Pane::Gear);
        // The plots in the View menu's order (the TSA last).
        let stack: Vec<TileId> = Pane::ALL
            .into_iter()
            .filter(|&p| p != Pane::Gear)
            .map(|p| tab(&mut tiles, p))
            .collect();
        // The TSA's tile holds two plots (the carrier's and the planets'): twice the height.
        let tsa = *stack.last().expect("the stack's views");
        let mut column = Linear::new(LinearDir::Vertical, stack);
        column.shares.set_share(tsa, 2.0);
        let plots = tiles.insert_container(Container::Linear(column));
        let root = tiles.insert_container(Container::Linear(Linear::new_binary(
            LinearDir::Horizontal,
            [gear, plots],
            0.42,
        )));
        let mut layout = Self {
            tree: Tree::new(egui::Id::unique("gearscope tiles"), root, tiles),
            enlarged: None,
        };
        layout.sync(&LiveOptions::default());
        layout
    }
}

impl Layout {
    fn tile_of(&self, p: Pane) -> Option<TileId> {
        self.tree.tiles.find_pane(&p)
    }

    /// Whether view `p` is shown (in the tiles, or enlarged).
    pub fn is_open(&self, p: Pane) -> bool {
        self.tile_of(p)
            .is_some_and(|id| self.tree.tiles.is_visible(id))
    }

    /// The view enlarged over the whole area, if one is.
    pub fn enlarged(&self) -> Option<Pane> {
        self.enlarged
    }

    /// Whether every view is in the tree once (a saved layout from another version may
    /// lack one: the window then starts from the default).
    pub fn is_complete(&self) -> bool {
        Pane::ALL.iter().all(|&p| self.tile_of(p).is_some())
    }

    /// Shows or hides view `p`, and the containers above it that hold nothing else.
    fn set_open(&mut self, p: Pane, open: bool) {
        let Some(id) = self.tile_of(p) else {
            return;
        };
        let tiles = &mut self.tree.tiles;
        tiles.set_visible(id, open);
        let mut child = id;
        while let Some(parent) = tiles.parent_of(child) {
            let shown = match tiles.get(parent) {
                Some(Tile::Container(c)) => c.children().any(|&k| tiles.is_visible(k)),
                _ => true,
            };
            tiles.set_visible(parent, shown);
            // A tab on the way up is brought to the front: the one that holds `p`.
            if let Some(Tile::Container(Container::Tabs(t))) = tiles.get_mut(parent)
                && open
            {
                t.set_active(child);
            }
            child = parent;
        }
        if !open && self.enlarged == Some(p) {
            self.enlarged = None;
        }
    }

    /// Does `change` (the caller sets the flags of [`LayoutChange::live_flag`]).
    pub fn apply(&mut self, change: LayoutChange) {
        match change {
            LayoutChange::Enlarge(p) => {
                self.set_open(p, true);
                self.enlarged = Some(p);
            }
            LayoutChange::Restore => self.enlarged = None,
            LayoutChange::Close(p) => self.set_open(p, false),
            LayoutChange::Open(p) => self.set_open(p, true),
            LayoutChange::Reset => *self = Self::default(),
        }
    }

    /// Shows the spectrogram's and the TSA's tiles exactly while `live` computes them.
    pub fn sync(&mut self, live: &LiveOptions) {
        for p in Pane::ALL {
            if let Some(on) = p.live_shown(live)
                && on != self.is_open(p)
            {
                self.set_open(p, on);
            }
        }
    }

    /// Draws the views into `ui` (the tiles, or the enlarged view with a bar to restore
    /// it) and returns what they asked for.
    pub fn show(&mut self, ui: &mut egui::Ui, state: &State, caches: &mut Caches) -> Requests {
        if let Some(p) = self.enlarged {
            let mut out = Requests::new();
            ui.horizontal(|ui| {
                ui.strong(p.title());
                if ui
                    .button("restore")
                    .on_hover_text("Back to the tiles (Esc).")
                    .clicked()
                {
                    out.push(Request::Layout(LayoutChange::Restore));
                }
            });
            ui.separator();
            out.extend(panes::show(p, ui, state, caches));
            return out;
        }
        let mut behavior = Tiling {
            state,
            caches,
            out: Requests::new(),
        };
        self.tree.ui(&mut behavior, ui);
        behavior.out
    }
}

/// egui_tiles' view of the explorer: a pane's contents are its view's, its tab bar
/// carries *enlarge* and *close*.
struct Tiling<'a> {
    state: &'a State,
    caches: &'a mut Caches,
    out: Requests,
}

impl Behavior<Pane> for Tiling<'_> {
    fn pane_ui(&mut self, ui: &mut egui::Ui, _tile: TileId, pane: &mut Pane) -> UiResponse {
        let asked = panes::show(*pane, ui, self.state, self.caches);
        self.out.extend(asked);
        UiResponse::None
    }

    fn tab_title_for_pane(&mut self, pane: &Pane) -> egui::WidgetText {
        pane.title().into()
    }

    fn top_bar_right_ui(
        &mut self,
        tiles: &Tiles<Pane>,
        ui: &mut egui::Ui,
        _tile: TileId,
        tabs: &egui_tiles::Tabs,
        _scroll_offset: &mut f32,
    ) {
        let Some(&pane) = tabs.active.and_then(|id| tiles.get_pane(&id)) else {
            return;
        };
        // Right to left.
        if ui
            .small_button("close")
            .on_hover_text(format!(
                "Hide the {} (the View menu opens it again).",
                pane.title()
            ))
            .clicked()
        {
            self.out.push(Request::Layout(LayoutChange::Close(pane)));
        }
        if ui
            .small_button("enlarge")
            .on_hover_text(format!(
                "Show the {} over the whole area (restore: Esc).",
                pane.title()
            ))
            .clicked()
        {
            self.out.push(Request::Layout(LayoutChange::Enlarge(pane)));
        }
    }

    fn tab_bar_height(&self, _style: &egui::Style) -> f32 {
        20.0
    }

    fn gap_width(&self, _style: &egui::Style) -> f32 {
        4.0
    }

    fn simplification_options(&self) -> SimplificationOptions {
        SimplificationOptions {
            all_panes_must_have_tabs: true,
            ..SimplificationOptions::default()
        }
    }
}

/// The *View* menu: each view's checkbox (shown or hidden), the legends and the
/// frame-time overlay (both off by default), *Reset layout*.
pub fn menu(ui: &mut egui::Ui, layout: &Layout, live: &LiveOptions) -> Requests {
    let mut out = Requests::new();
    ui.menu_button("View", |ui| {
        for p in Pane::ALL {
            let mut open = layout.is_open(p);
            if ui.checkbox(&mut open, p.title()).changed() {
                let change = if open {
                    LayoutChange::Open(p)
                } else {
                    LayoutChange::Close(p)
                };
                out.push(Request::Layout(change));
            }
        }
        ui.separator();
        let mut edited = *live;
        ui.checkbox(&mut edited.legends, "legends in the plots")
            .on_hover_text("Drawn inside the plots, over the right of the curves; the captions above the plots name the colours either way.");
        ui.checkbox(&mut edited.debug_overlay, "frame-time overlay")
            .on_hover_text("UI CPU and frames/s, the analysis' time, the history's size (bottom right, over the envelope spectrum).");
        super::request::if_edited(&mut out, live, edited, Request::Live);
        ui.separator();
        if ui
            .button("Reset layout")
            .on_hover_text(
                "Every view back where it starts, the control panel's sections and width too.",
            )
            .clicked()
        {
            out.push(Request::Layout(LayoutChange::Reset));
            ui.close();
        }
    })
    .response
    .on_hover_text("Show or hide a view; drag a tab to move it, its edge to resize it.");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every view is in the default layout once; the spectrogram and the TSA are hidden
    /// (their flags are off by default), the rest shown.
    #[test]
    fn the_default_layout_holds_every_view() {
        let l = Layout::default();
        assert!(l.is_complete());
        for p in Pane::ALL {
            assert_eq!(l.is_open(p), !p.follows_live(), "{p:?}");
        }
        assert_eq!(l.enlarged(), None);
    }

    /// Closing hides a view and reopening shows it again; enlarging shows it alone and a
    /// closed enlarged view is no longer enlarged; reset brings the default back.
    #[test]
    fn views_close_reopen_enlarge_and_reset() {
        let mut l = Layout::default();
        l.apply(LayoutChange::Close(Pane::Waveform));
        assert!(!l.is_open(Pane::Waveform));
        assert!(l.is_open(Pane::Stiffness));
        l.apply(LayoutChange::Open(Pane::Waveform));
        assert!(l.is_open(Pane::Waveform));
        l.apply(LayoutChange::Enlarge(Pane::Envelope));
        assert_eq!(l.enlarged(), Some(Pane::Envelope));
        l.apply(LayoutChange::Restore);
        assert_eq!(l.enlarged(), None);
        l.apply(LayoutChange::Enlarge(Pane::Gear));
        l.apply(LayoutChange::Close(Pane::Gear));
        assert_eq!(l.enlarged(), None);
        assert!(!l.is_open(Pane::Gear));
        l.apply(LayoutChange::Reset);
        assert!(l.is_open(Pane::Gear));
        // The closes of the views with a flag say which flag, and how.
        assert_eq!(
            LayoutChange::Close(Pane::Tsa).live_flag(),
            Some((Pane::Tsa, false))
        );
        assert_eq!(LayoutChange::Close(Pane::Waveform).live_flag(), None);
    }

    /// The spectrogram's and the TSA's tiles follow their flags.
    #[test]
    fn flagged_views_follow_the_live_options() {
        let mut l = Layout::default();
        let live = LiveOptions {
            tsa: true,
            ..LiveOptions::default()
        };
        l.sync(&live);
        assert!(l.is_open(Pane::Tsa));
        assert!(!l.is_open(Pane::Spectrogram));
        l.sync(&LiveOptions::default());
        assert!(!l.is_open(Pane::Tsa));
    }

    /// A saved layout reads back as itself (what the window stores between sessions).
    #[test]
    fn a_layout_round_trips_through_serde() {
        let mut l = Layout::default();
        l.apply(LayoutChange::Close(Pane::Waveform));
        l.apply(LayoutChange::Enlarge(Pane::Spectrum));
        let json = serde_json::to_string(&l).unwrap();
        let back: Layout = serde_json::from_str(&json).unwrap();
        assert!(back.is_complete());
        assert!(!back.is_open(Pane::Waveform));
        assert_eq!(back.enlarged(), Some(Pane::Spectrum));
    }
}
