#pragma once
// FrameSequence: what the app calls once per output.every step. For each requested field
// it renders the view and queues dir/<field>_<index>.png (index 0, 1, ... zero-padded to
// 5 digits, the naming make_movie reads). Colour ranges do not flicker: an explicit
// range is used as given; otherwise the range widens over the first `warmup_frames`
// frames in which the field is non-trivial (a jet ramping up from rest) and then stays
// fixed for the rest of the run. Cost per frame and field: one render (~12 ms at
// 1024x768) plus one PNG on the encoder thread (~12 ms).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/colour_range.hpp"
#include "render/frame_renderer.hpp"
#include "sim/view.hpp"

namespace je::render {

class PngQueue;

struct FrameSequenceSpec {
  std::string dir;                              // frames directory (created if missing)
  std::vector<std::string> fields{"speed"};     // je::kFieldNames entries or hot_spots
  int w = 1024, h = 768;
  bool arrows = false;                          // on the speed frames (needs ux, uy)
  int arrow_spacing_px = 24;
  std::string grain_colour = "displacement";    // FrameStyle::grain_colour
  std::string theme = "dark";                   // FrameStyle::theme
  std::map<std::string, ColourRange> ranges;    // explicit ranges (e.g. from the scene)
  int warmup_frames = 5;
  int encoder_threads = 1;
};

class FrameSequence {
 public:
  explicit FrameSequence(FrameSequenceSpec spec);  // throws je::InputError on bad fields
  ~FrameSequence();                                // finishes pending PNGs
  FrameSequence(const FrameSequence&) = delete;
  FrameSequence& operator=(const FrameSequence&) = delete;

  void add(const FrameView& v);  // renders every field of this frame, queues the PNGs
  void finish();                 // waits for the PNGs; rethrows the first write error
  int frames() const { return index_; }
  ColourRange range(const std::string& field) const;

 private:
  struct Track { ColourRange range; int seen = 0; bool fixed = false; };
  FrameSequenceSpec spec_;
  FrameRenderer renderer_;
  std::unique_ptr<PngQueue> queue_;
  std::map<std::string, Track> tracks_;
  int index_ = 0;
};

}  // namespace je::render
