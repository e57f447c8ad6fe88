#include "render/frame_sequence.hpp"

#include <filesystem>

#include "render/movie.hpp"
#include "render/png_queue.hpp"

namespace je::render {

FrameSequence::FrameSequence(FrameSequenceSpec spec)
    : spec_(std::move(spec)), renderer_(spec_.w, spec_.h),
      queue_(std::make_unique<PngQueue>(spec_.encoder_threads, 3)) {
  if (spec_.fields.empty()) throw InputError("render", "output.fields", "no frame fields requested");
  FrameView probe;
  for (const std::string& f : spec_.fields) {
    select_field(probe, f);  // throws InputError for an unknown name
    Track t;
    auto it = spec_.ranges.find(f);
    if (it != spec_.ranges.end()) {
      if (!it->second.valid())
        throw InputError("render", "output.range." + f, "colour range needs min < max");
      t.range = it->second;
      t.fixed = true;
    }
    tracks_[f] = t;
  }
  std::error_code ec;
  std::filesystem::create_directories(spec_.dir, ec);
  if (ec) throw InputError("render", "output.frames", "cannot create frames directory " + spec_.dir +
                                                          ": " + ec.message());
}

FrameSequence::~FrameSequence() = default;  // PngQueue's destructor drains the queue

void FrameSequence::add(const FrameView& v) {
  for (const std::string& name : spec_.fields) {
    Track& t = tracks_[name];
    const FieldView& f = select_field(v, name);
    if (!t.fixed && !f.empty()) {
      const ColourRange r = fix_range(f, name);
      if (r.valid()) {
        t.range = merge(t.range, r);
        t.fixed = ++t.seen >= spec_.warmup_frames;
      }
    }
    FrameStyle s;
    s.field = name;
    s.lo = t.range.lo;
    s.hi = t.range.hi;
    s.arrows = spec_.arrows && name == "speed";
    s.arrow_spacing_px = spec_.arrow_spacing_px;
    s.grain_colour = spec_.grain_colour;
    s.theme = spec_.theme;
    queue_->push((std::filesystem::path(spec_.dir) / frame_filename(name, index_)).string(),
                 renderer_.render(v, s));
  }
  ++index_;
}

void FrameSequence::finish() { queue_->flush(); }

ColourRange FrameSequence::range(const std::string& field) const {
  auto it = tracks_.find(field);
  return it == tracks_.end() ? ColourRange{} : it->second.range;
}

}  // namespace je::render
