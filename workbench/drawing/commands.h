// The drawing commands inside the module (drawing.h's entry points), one file each.
#pragma once

#include "workbench/drawing/drawing.h"

namespace beams::cli {

int RunRender(const RenderCommand& command);
void RenderImage(const RenderCommand& command, render::RgbaImage* image);
std::string RendererVersionsOrThrow();
int RenderPng(const RenderCommand& command, std::string* png);
int RunTune(const TuneCommand& command);

}  // namespace beams::cli
