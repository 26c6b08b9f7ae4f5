#pragma once
// The ImGui panels. Each draws into the current ImGui window and edits GuiState (calling touch()
// or touchTf() when it changes what the renderer sees).
#include "app/viewer/gui_state.hpp"

namespace ll::app {

void drawTransferFunctionPanel(GuiState& s);
void drawLayersPanel(GuiState& s);
void drawLensesPanel(GuiState& s);
void drawRenderingPanel(GuiState& s);
void drawStatisticsPanel(GuiState& s);
void drawHandsPanel(GuiState& s);
void drawSlicesPanel(GuiState& s);   // layout, convention, window/level, overlay, cursor, look here
void drawSessionPanel(GuiState& s);  // save / load the view as JSON
void drawFilePanel(GuiState& s);     // open... (the dialog) and the recent files
// The open-file dialog (a window of its own while s.fileDialogOpen) and the alert for a file that
// could not be opened (over the top of the view x0..x0+w), drawn whether the panels show or not.
void drawFileDialog(GuiState& s);
void drawAlert(GuiState& s, float x0, float y0, float w);

// Lens outlines and the hand skeleton over the render view (x0, y0, w, h in ImGui coordinates).
void drawOverlay(GuiState& s, float x0, float y0, float w, float h);

}  // namespace ll::app
