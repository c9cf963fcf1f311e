#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "render/internal/gl_canvas.h"
#include "render/internal/map_layers.h"
#include "render/offscreen_context.h"
#include "render/text.h"

namespace hush {
namespace {

using internal::MapTransform;
using internal::Pixel;
using internal::PixelRect;
using internal::Stroke;

constexpr Rgb kBackground{30, 34, 42};  // title bar and panel
constexpr Rgb kMapSurround{48, 54, 64};
constexpr Rgb kText{238, 238, 238};
constexpr Rgb kDimText{170, 176, 186};
constexpr Rgb kInk{20, 20, 20};
constexpr Rgb kLinkUp{250, 250, 250};
constexpr Rgb kLinkDown{225, 45, 45};
constexpr Rgb kLabelBackground{255, 255, 255};

// Where the parts of a frame go, in px, from its size alone.
struct Layout {
  int width = 0, height = 0;
  int title_height = 0;
  PixelRect map_area;
  PixelRect panel;
  int title_font = 0, name_font = 0, panel_font = 0;
  int row_height = 0;  // of a panel row
  int pad = 0;

  explicit Layout(const FrameOptions& options) : width(options.width), height(options.height) {
    title_height = std::max(24, static_cast<int>(std::lround(height * 0.075)));
    const int panel_width = std::max(150, static_cast<int>(std::lround(width * 0.24)));
    const int margin = std::max(4, static_cast<int>(std::lround(height * 0.025)));
    map_area = {static_cast<double>(margin), static_cast<double>(title_height + margin),
                static_cast<double>(width - panel_width - margin),
                static_cast<double>(height - margin)};
    panel = {static_cast<double>(width - panel_width), static_cast<double>(title_height),
             static_cast<double>(width), static_cast<double>(height)};
    title_font = std::max(12, title_height * 9 / 20);
    name_font = std::max(11, static_cast<int>(std::lround(height * 0.028)));
    panel_font = std::max(10, static_cast<int>(std::lround(height * 0.026)));
    row_height = panel_font * 17 / 10;
    pad = std::max(4, panel_font * 3 / 4);
  }

  // Top of panel row k, and the left end of its text (after a swatch).
  double RowTop(int k) const { return panel.top + pad + k * row_height; }
  double SwatchCentreX() const { return panel.left + pad + row_height * 0.5; }
  int TextLeft() const { return static_cast<int>(panel.left + pad + row_height * 1.3); }
  int RowBaseline(int k) const {
    return static_cast<int>(RowTop(k) + 0.5 * row_height + 0.36 * panel_font);
  }
  int RowCount() const { return static_cast<int>((panel.bottom - panel.top - pad) / row_height); }
};

// The legend's entries, top to bottom: what each kind of mark means.
enum class LegendEntry { kGoal, kGhost, kGhostRing, kGhostCentre, kLinkUp, kLinkDown, kEvent };

std::vector<LegendEntry> LegendEntries(int robot_count, const FrameOptions& options) {
  std::vector<LegendEntry> entries{LegendEntry::kGoal};
  if (robot_count > 1 && options.ghosts) {
    entries.insert(entries.end(),
                   {LegendEntry::kGhost, LegendEntry::kGhostRing, LegendEntry::kGhostCentre});
  }
  if (robot_count > 1 && options.links) {
    entries.insert(entries.end(), {LegendEntry::kLinkUp, LegendEntry::kLinkDown});
  }
  entries.push_back(LegendEntry::kEvent);
  return entries;
}

// Panel rows: time, epoch, a blank, robots, a blank, links (with more than
// two robots first the team's link, then the pairs), a blank, legend.
struct PanelRows {
  int robots = 3;
  int links = 0;
  int team = -1;  // the team's link, with more than two robots
  int first_pair = 0;
  int shown_links = 0;
  int more = -1;   // where too many pairs to fit: the row that counts the others
  int hidden = 0;  // the pairs not shown
  int legend = 0;
  PanelRows(int robot_count, int row_count, int legend_rows) {
    links = robots + robot_count + 1;
    if (robot_count > 2) team = links + 1;
    first_pair = robot_count > 2 ? links + 2 : links + 1;
    const int pairs = PairCount(robot_count);
    // The legend at the bottom, the links in between as they fit.
    legend = std::max(first_pair, row_count - legend_rows);
    shown_links = std::clamp(legend - first_pair, 0, pairs);
    if (shown_links < pairs && shown_links > 0) {
      more = first_pair + --shown_links;
      hidden = pairs - shown_links;
    }
  }
};

std::string FormatSeconds(double seconds) {
  char text[64];
  std::snprintf(text, sizeof text, "t = %.1f s", seconds);
  return text;
}

std::string JoinCaption(const Caption& caption) {
  std::string text = caption.world;
  auto add = [&text](const char* label, const std::string& value) {
    if (value.empty()) return;
    if (!text.empty()) text += "    ";
    text += label + value;
  };
  add("policy: ", caption.policy);
  add("communication: ", caption.communication);
  add("outcome: ", caption.outcome);
  return text;
}

// The last epoch begun at or before `step`; nullptr before the first.
const EpochEntry* EpochAt(const EpisodeRecord& record, std::int64_t step) {
  const auto after =
      std::upper_bound(record.epochs.begin(), record.epochs.end(), step,
                       [](std::int64_t s, const EpochEntry& entry) { return s < entry.step; });
  return after == record.epochs.begin() ? nullptr : &*(after - 1);
}

// A ghost's two layers: its translucent fill goes under the robots, its
// ring and diamond over them, so a ghost where a robot is stays visible.
enum class GhostLayer { kFill, kMarks };

// Robot `imaginer`'s picture of a teammate of `radius` px at `at`: a
// translucent dashed ring in the imaginer's colour around a diamond in the
// colour of the robot imagined (so a ghost is never a robot's solid disc,
// nor a goal's flag).
void DrawGhost(Pixel at, double radius, double line_width, Rgb imaginer, Rgb imagined,
               GhostLayer layer) {
  if (layer == GhostLayer::kFill) {
    internal::FillDisc(at, radius, imaginer, 0.28);
    return;
  }
  internal::StrokeCircle(at, radius, line_width, imaginer, 0.95, Stroke::kDashed);
  const double half = std::max(3.0, radius * 0.38);
  const std::vector<Pixel> diamond{
      {at.x, at.y - half}, {at.x + half, at.y}, {at.x, at.y + half}, {at.x - half, at.y}};
  internal::FillConvex(diamond, imagined, 0.9);
  internal::StrokePath(diamond, true, 1.0, kInk, 0.8);
}

// The area two boxes share, px^2.
double Overlap(const PixelRect& a, const PixelRect& b) {
  const double w = std::min(a.right, b.right) - std::max(a.left, b.left);
  const double h = std::min(a.bottom, b.bottom) - std::max(a.top, b.top);
  return w > 0 && h > 0 ? w * h : 0.0;
}

void DrawCross(Pixel centre, double size, double width) {
  const std::vector<Pixel> a{{centre.x - size, centre.y - size},
                             {centre.x + size, centre.y + size}};
  const std::vector<Pixel> b{{centre.x - size, centre.y + size},
                             {centre.x + size, centre.y - size}};
  for (const auto* line : {&a, &b})
    internal::StrokePath(*line, false, width * 2.0, kLabelBackground);
  for (const auto* line : {&a, &b}) internal::StrokePath(*line, false, width, kLinkDown);
}

}  // namespace

SceneSpec MakeScene(const ContinuousSpec& world) {
  return {world.physics, world.goals,
          CellGrid{world.physics.bounds, world.abstraction.rows, world.abstraction.cols}};
}

void CheckRecord(const EpisodeRecord& record, int robot_count) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("episode record: " + what);
  };
  if (record.robot_count != robot_count) {
    fail("has " + std::to_string(record.robot_count) + " robots, the scene " +
         std::to_string(robot_count));
  }
  if (record.frame_count < 0 ||
      record.poses.size() != 2 * static_cast<std::size_t>(record.frame_count) * robot_count) {
    fail(std::to_string(record.poses.size()) + " pose values for " +
         std::to_string(record.frame_count) + " frames of " + std::to_string(robot_count) +
         " robots");
  }
  if (!(record.step_duration > 0.0) || record.frame_every < 1) {
    fail("step_duration must be > 0 and frame_every >= 1");
  }
  const std::size_t n = static_cast<std::size_t>(robot_count);
  for (const EpochEntry& entry : record.epochs) {
    if (entry.believed.size() != n * n ||
        entry.links.size() != static_cast<std::size_t>(PairCount(robot_count))) {
      fail("epoch " + std::to_string(entry.epoch) + " has " +
           std::to_string(entry.believed.size()) + " believed positions and " +
           std::to_string(entry.links.size()) + " links for " + std::to_string(robot_count) +
           " robots");
    }
  }
}

struct SceneRenderer::Impl {
  SceneSpec scene;
  FrameOptions options;
  Layout layout;
  MapTransform map;
  std::vector<LegendEntry> legend;
  PanelRows rows;
  OffscreenContext context;
  TextPainter regular{FontWeight::kRegular};
  TextPainter bold{FontWeight::kBold};
  TextCache regular_sprites{regular};
  TextCache bold_sprites{bold};
  // The context's background: the static layers with the words of this caption.
  std::optional<Caption> background_caption;
  std::vector<cv::Size> name_sizes;  // of each robot's label at name_font
  int name_descent = 0;
  int link_font = 0;  // of the link rows, small enough for the longest pair of names

  Impl(SceneSpec spec, const FrameOptions& frame)
      : scene(std::move(spec)),
        options(frame),
        layout(frame),
        map(scene.physics.bounds, layout.map_area),
        legend(LegendEntries(static_cast<int>(scene.physics.robots.size()), frame)),
        rows(static_cast<int>(scene.physics.robots.size()), layout.RowCount(),
             static_cast<int>(legend.size())),
        context(frame.width, frame.height, frame.samples) {
    for (const RobotSpec& robot : scene.physics.robots) {
      name_sizes.push_back(regular.Measure(robot.name, layout.name_font, &name_descent));
    }
    link_font = LinkFont();
  }

  // Draws the static layers anti-aliased, writes their words, keeps the
  // result as the background texture of frames with this caption.
  void MakeBackground(const Caption& caption) {
    context.Begin(Sampling::kMultisampled);
    internal::BeginCanvas(layout.width, layout.height, &kBackground);
    DrawStatic();
    cv::Mat image;
    context.ReadBgr(image);
    StaticText(image, caption);
    context.StoreBackground(image);
    background_caption = caption;
  }

  int robot_count() const { return static_cast<int>(scene.physics.robots.size()); }

  std::string LinkText(int i, int j, const EpochEntry* epoch) const {
    std::string text = scene.physics.robots[i].name + " - " + scene.physics.robots[j].name;
    if (epoch != nullptr) text += epoch->links[PairIndex(i, j, robot_count())] ? "  up" : "  down";
    return text;
  }

  // The panel font, shrunk until every link row (with "down") fits the panel.
  int LinkFont() const {
    const int room = static_cast<int>(layout.panel.right - layout.pad) - layout.TextLeft();
    const EpochEntry down{0, 0, {}, std::vector<std::uint8_t>(PairCount(robot_count()), 0)};
    int font = layout.panel_font;
    for (int i = 0; i < robot_count(); ++i) {
      for (int j = i + 1; j < robot_count(); ++j) {
        font = std::min(font, regular.FitHeight(LinkText(i, j, &down), layout.panel_font, room));
      }
    }
    return font;
  }
  double Radius(int robot) const { return scene.physics.robots[robot].radius * map.scale(); }
  double LineWidth(double metres, double least) const {
    return std::max(least, metres * map.scale());
  }

  // Title bar, panel, map, and the panel's fixed swatches.
  void DrawStatic() {
    internal::FillRect(layout.map_area, kMapSurround);
    internal::FillRect(
        {0, 0, static_cast<double>(layout.width), static_cast<double>(layout.title_height)},
        kBackground);
    internal::FillRect(layout.panel, kBackground);
    internal::DrawTerrain(scene.physics.bounds, scene.physics.terrain, map);
    if (scene.grid && options.grid_lines) internal::DrawGridLines(*scene.grid, map);
    internal::DrawGoals(scene.goals, map);
    const double swatch = layout.row_height * 0.32;
    for (int i = 0; i < robot_count(); ++i) {
      const Pixel centre{layout.SwatchCentreX(),
                         layout.RowTop(rows.robots + i) + 0.5 * layout.row_height};
      internal::FillDisc(centre, swatch, RobotColour(i));
      internal::StrokeCircle(centre, swatch, 1.5, kInk);
    }
    for (std::size_t k = 0; k < legend.size(); ++k)
      LegendSwatch(rows.legend + static_cast<int>(k), legend[k]);
  }

  void LegendSwatch(int row, LegendEntry entry) {
    const double swatch = layout.row_height * 0.32;
    const Pixel centre{layout.SwatchCentreX(), layout.RowTop(row) + 0.5 * layout.row_height};
    switch (entry) {
      case LegendEntry::kGoal:
        internal::DrawFlag({centre.x - swatch * 0.7, centre.y + swatch * 1.1}, swatch * 2.3,
                           RobotColour(0));
        return;
      case LegendEntry::kGhost:
        for (const GhostLayer layer : {GhostLayer::kFill, GhostLayer::kMarks}) {
          DrawGhost(centre, swatch * 1.45, 1.5, RobotColour(0), RobotColour(1), layer);
        }
        return;
      case LegendEntry::kGhostRing:
      case LegendEntry::kGhostCentre:
        return;
      case LegendEntry::kLinkUp:
      case LegendEntry::kLinkDown:
        LinkSwatch(row, entry == LegendEntry::kLinkUp);
        return;
      case LegendEntry::kEvent:
        DrawCross(centre, swatch * 0.8, 2.0);
        return;
    }
  }

  // The words of a legend entry.
  std::string LegendText(LegendEntry entry) const {
    switch (entry) {
      case LegendEntry::kGoal:
        return "goal, in its robot's colour";
      case LegendEntry::kGhost:
        return scene.physics.robots[0].name + " imagines " + scene.physics.robots[1].name;
      case LegendEntry::kGhostRing:
        return "ring: who imagines";
      case LegendEntry::kGhostCentre:
        return "diamond: whom";
      case LegendEntry::kLinkUp:
        return "link up at epoch start";
      case LegendEntry::kLinkDown:
        return "link down";
      case LegendEntry::kEvent:
        return "contact / water";
    }
    return {};
  }

  void LinkSwatch(int row, bool up) {
    const double y = layout.RowTop(row) + 0.5 * layout.row_height;
    const double half = layout.row_height * 0.45;
    const std::vector<Pixel> line{{layout.SwatchCentreX() - half, y},
                                  {layout.SwatchCentreX() + half, y}};
    internal::StrokePath(line, false, 2.5, up ? kLinkUp : kLinkDown, 1.0,
                         up ? Stroke::kSolid : Stroke::kDashed);
  }

  Pixel PoseAt(const EpisodeRecord& record, int frame, int robot) const {
    return map.ToPixel(record.Pose(frame, robot));
  }

  void DrawTrails(const EpisodeRecord& record, int frame) {
    const int stride = std::max(1, frame / 1500);
    for (int i = 0; i < robot_count(); ++i) {
      std::vector<Pixel> trail;
      for (int f = 0; f < frame; f += stride) trail.push_back(PoseAt(record, f, i));
      trail.push_back(PoseAt(record, frame, i));
      internal::StrokePath(trail, false, LineWidth(0.04, 2.0), RobotColour(i), 0.75);
    }
  }

  void DrawLinks(const EpisodeRecord& record, int frame, const EpochEntry& epoch) {
    for (int i = 0; i < robot_count(); ++i) {
      for (int j = i + 1; j < robot_count(); ++j) {
        const bool up = epoch.links[PairIndex(i, j, robot_count())] != 0;
        internal::StrokePath({PoseAt(record, frame, i), PoseAt(record, frame, j)}, false,
                             LineWidth(up ? 0.035 : 0.03, 2.0), up ? kLinkUp : kLinkDown,
                             up ? 0.9 : 0.85, up ? Stroke::kSolid : Stroke::kDashed);
      }
    }
  }

  // Robot i's belief about robot j, of j's size (DrawGhost).
  void DrawGhosts(const EpochEntry& epoch, GhostLayer layer) {
    const int n = robot_count();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const Pixel at = map.ToPixel(epoch.believed[static_cast<std::size_t>(i * n + j)]);
        DrawGhost(at, Radius(j), LineWidth(0.02, 1.5), RobotColour(i), RobotColour(j), layer);
      }
    }
  }

  // Where the events up to `frame` are marked: a water entry where it
  // happened, a contact between the two centres.
  std::vector<Pixel> EventMarks(const EpisodeRecord& record, int frame) const {
    const std::int64_t step = record.FrameStep(frame);
    std::vector<Pixel> marks;
    for (const PhysicsEvent& event : record.events) {
      if (event.step > step || event.kind == EventKind::kSeparation) continue;
      const Vec2 at = event.kind == EventKind::kWaterEntry
                          ? event.position
                          : 0.5 * (event.position + event.other_position);
      marks.push_back(map.ToPixel(at));
    }
    return marks;
  }
  double CrossSize() const { return 0.18 * map.scale(); }

  void DrawRobots(const EpisodeRecord& record, int frame, const std::vector<PixelRect>& labels) {
    for (int i = 0; i < robot_count(); ++i) {
      const Pixel at = PoseAt(record, frame, i);
      internal::FillDisc(at, Radius(i), RobotColour(i));
      internal::StrokeCircle(at, Radius(i), LineWidth(0.025, 1.5), kInk);
    }
    for (const PixelRect& box : labels) internal::FillRect(box, kLabelBackground, 0.78);
  }

  // What a label should not cover in `frame`: the robots' discs (first,
  // robot by robot), the ghosts of the frame's epoch, and the event marks.
  struct LabelObstacles {
    std::vector<PixelRect> bodies;  // robots, then ghosts
    std::vector<PixelRect> marks;
  };
  LabelObstacles ObstaclesOf(const EpisodeRecord& record, int frame) const {
    LabelObstacles obstacles;
    auto add = [&obstacles](Pixel at, double r) {
      obstacles.bodies.push_back({at.x - r, at.y - r, at.x + r, at.y + r});
    };
    const int n = robot_count();
    for (int i = 0; i < n; ++i) add(PoseAt(record, frame, i), Radius(i));
    const EpochEntry* epoch = EpochAt(record, record.FrameStep(frame));
    for (int i = 0; epoch != nullptr && options.ghosts && i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j)
          add(map.ToPixel(epoch->believed[static_cast<std::size_t>(i * n + j)]), Radius(j));
      }
    }
    const double cross = CrossSize();
    for (const Pixel& mark : EventMarks(record, frame)) {
      obstacles.marks.push_back({mark.x - cross, mark.y - cross, mark.x + cross, mark.y + cross});
    }
    return obstacles;
  }

  // The label boxes of the robots' names, placed robot by robot: above the
  // disc, else below, right or left of it, whichever first covers no other
  // label, event mark, robot or ghost (else the one that covers least),
  // inside the frame below the title.
  std::vector<PixelRect> PlaceLabels(const EpisodeRecord& record, int frame) const {
    const LabelObstacles obstacles = ObstaclesOf(record, frame);
    std::vector<PixelRect> labels;
    for (int i = 0; i < robot_count(); ++i) {
      double best_cost = -1.0;
      PixelRect best;
      for (const PixelRect& candidate : LabelCandidates(i, PoseAt(record, frame, i))) {
        double cost = 0.0;
        for (const PixelRect& other : labels) cost += 4.0 * Overlap(candidate, other);
        for (const PixelRect& mark : obstacles.marks) cost += 4.0 * Overlap(candidate, mark);
        for (std::size_t k = 0; k < obstacles.bodies.size(); ++k) {
          if (k != static_cast<std::size_t>(i)) cost += Overlap(candidate, obstacles.bodies[k]);
        }
        if (best_cost < 0.0 || cost < best_cost) best_cost = cost, best = candidate;
        if (cost == 0.0) break;
      }
      labels.push_back(best);
    }
    return labels;
  }

  // Robot i's label box above, below, right and left of its disc, each kept
  // inside the frame below the title.
  std::vector<PixelRect> LabelCandidates(int robot, Pixel at) const {
    const cv::Size size = name_sizes[robot];
    const double pad = layout.name_font * 0.25;
    const double width = size.width + 2 * pad, height = layout.name_font * 1.2 + pad;
    const double gap = Radius(robot) + 3.0;
    const Pixel corners[] = {{at.x - 0.5 * width, at.y - gap - height},
                             {at.x - 0.5 * width, at.y + gap},
                             {at.x + gap, at.y - 0.5 * height},
                             {at.x - gap - width, at.y - 0.5 * height}};
    std::vector<PixelRect> boxes;
    for (const Pixel& corner : corners) {
      const double left = std::clamp(corner.x, 0.0, layout.width - width);
      const double top =
          std::clamp(corner.y, static_cast<double>(layout.title_height), layout.height - height);
      boxes.push_back({left, top, left + width, top + height});
    }
    return boxes;
  }

  void DrawFrame(const EpisodeRecord& record, int frame, const EpochEntry* epoch,
                 const std::vector<PixelRect>& labels) {
    context.Begin(Sampling::kSingle);
    context.DrawBackground();
    internal::BeginCanvas(layout.width, layout.height, nullptr);
    if (options.trails) DrawTrails(record, frame);
    if (epoch != nullptr && options.links && robot_count() > 1) DrawLinks(record, frame, *epoch);
    if (epoch != nullptr && options.ghosts) DrawGhosts(*epoch, GhostLayer::kFill);
    DrawRobots(record, frame, labels);
    if (epoch != nullptr && options.ghosts) DrawGhosts(*epoch, GhostLayer::kMarks);
    // Event marks last: on top of robots and labels.
    for (const Pixel& mark : EventMarks(record, frame)) {
      DrawCross(mark, CrossSize(), LineWidth(0.04, 2.0));
    }
    if (epoch != nullptr) {
      for (int k = 0; k < rows.shown_links; ++k) {
        LinkSwatch(rows.first_pair + k, epoch->links[static_cast<std::size_t>(k)] != 0);
      }
      if (rows.team >= 0 && rows.team < rows.legend)
        LinkSwatch(rows.team, TeamLinkUp(epoch->links));
    }
  }

  // The words that do not move: title, panel headings, robot names, legend.
  void StaticText(cv::Mat& image, const Caption& caption) const {
    const std::string title = JoinCaption(caption);
    const int font = bold.FitHeight(title, layout.title_font, layout.width - 2 * layout.pad);
    const int title_baseline = layout.title_height / 2 + font * 7 / 20;
    bold.Draw(image, title, {layout.pad, title_baseline}, font, kText);
    const int left = static_cast<int>(layout.panel.left + layout.pad);
    const int text_left = layout.TextLeft();
    for (int i = 0; i < robot_count(); ++i) {
      regular.Draw(image, scene.physics.robots[i].name,
                   {text_left, layout.RowBaseline(rows.robots + i)}, layout.panel_font, kText);
    }
    if (robot_count() > 1) {
      bold.Draw(image, "links at epoch start", {left, layout.RowBaseline(rows.links)},
                layout.panel_font, kText);
    }
    const int room = static_cast<int>(layout.panel.right - layout.pad) - text_left;
    for (std::size_t k = 0; k < legend.size(); ++k) {
      const std::string text = LegendText(legend[k]);
      const int font = regular.FitHeight(text, layout.panel_font, room);
      const int row = rows.legend + static_cast<int>(k);
      regular.Draw(image, text, {text_left, layout.RowBaseline(row)}, font, kDimText);
    }
  }

  // The words that change: robot labels on the map, time, epoch, link states.
  void MovingText(cv::Mat& image, const EpisodeRecord& record, int frame, const EpochEntry* epoch,
                  const std::vector<PixelRect>& labels) {
    for (int i = 0; i < robot_count(); ++i) {
      const PixelRect& box = labels[static_cast<std::size_t>(i)];
      const cv::Point baseline(
          static_cast<int>(box.left + layout.name_font * 0.25),
          static_cast<int>(box.bottom - layout.name_font * 0.25 - name_descent));
      BlendSprite(image, regular_sprites.Get(scene.physics.robots[i].name, layout.name_font),
                  baseline, kInk);
    }
    const int left = static_cast<int>(layout.panel.left + layout.pad);
    const int font = layout.panel_font;
    const double seconds = static_cast<double>(record.FrameStep(frame)) * record.step_duration;
    BlendSprite(image, bold_sprites.Get(FormatSeconds(seconds), font),
                {left, layout.RowBaseline(0)}, kText);
    const std::string epoch_text = epoch == nullptr
                                       ? "before the first epoch"
                                       : "decision epoch " + std::to_string(epoch->epoch);
    BlendSprite(image, regular_sprites.Get(epoch_text, font), {left, layout.RowBaseline(1)},
                kDimText);
    int k = 0;
    for (int i = 0; i < robot_count() && k < rows.shown_links; ++i) {
      for (int j = i + 1; j < robot_count() && k < rows.shown_links; ++j, ++k) {
        BlendSprite(image, regular_sprites.Get(LinkText(i, j, epoch), link_font),
                    {layout.TextLeft(), layout.RowBaseline(rows.first_pair + k)}, kText);
      }
    }
    if (rows.more >= 0) {
      BlendSprite(
          image, regular_sprites.Get("+ " + std::to_string(rows.hidden) + " more pairs", link_font),
          {layout.TextLeft(), layout.RowBaseline(rows.more)}, kDimText);
    }
    if (rows.team >= 0 && rows.team < rows.legend) {
      const std::string team = epoch == nullptr           ? "team"
                               : TeamLinkUp(epoch->links) ? "team  up"
                                                          : "team  down";
      BlendSprite(image, regular_sprites.Get(team, link_font),
                  {layout.TextLeft(), layout.RowBaseline(rows.team)}, kText);
    }
  }
};

SceneRenderer::SceneRenderer(SceneSpec scene, const FrameOptions& options) {
  if (options.width < 160 || options.width > 8192 || options.height < 120 ||
      options.height > 8192) {
    throw std::invalid_argument("frame size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) +
                                " outside 160..8192 x 120..8192 px");
  }
  if (const auto problem = ValidateBox(scene.physics.bounds)) {
    throw std::invalid_argument("scene bounds: " + *problem);
  }
  if (!scene.goals.empty() && scene.goals.size() != scene.physics.robots.size()) {
    throw std::invalid_argument("scene: " + std::to_string(scene.goals.size()) + " goals for " +
                                std::to_string(scene.physics.robots.size()) + " robots");
  }
  if (scene.grid) CheckCellGrid(*scene.grid);
  impl_ = std::make_unique<Impl>(std::move(scene), options);
}

SceneRenderer::~SceneRenderer() = default;
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;

const SceneSpec& SceneRenderer::scene() const { return impl_->scene; }
const FrameOptions& SceneRenderer::options() const { return impl_->options; }

void SceneRenderer::Render(const EpisodeRecord& record, int frame, const Caption& caption,
                           cv::Mat& image) {
  CheckRecord(record, impl_->robot_count());
  if (frame < 0 || frame >= record.frame_count) {
    throw std::invalid_argument("frame " + std::to_string(frame) + " outside [0, " +
                                std::to_string(record.frame_count) + ")");
  }
  const EpochEntry* epoch = EpochAt(record, record.FrameStep(frame));
  if (!impl_->background_caption || *impl_->background_caption != caption) {
    impl_->MakeBackground(caption);
  }
  const std::vector<internal::PixelRect> labels = impl_->PlaceLabels(record, frame);
  impl_->DrawFrame(record, frame, epoch, labels);
  impl_->context.ReadBgr(image);
  impl_->MovingText(image, record, frame, epoch, labels);
}

std::vector<cv::Rect2d> SceneRenderer::LabelBoxes(const EpisodeRecord& record, int frame) const {
  CheckRecord(record, impl_->robot_count());
  std::vector<cv::Rect2d> boxes;
  for (const internal::PixelRect& box : impl_->PlaceLabels(record, frame)) {
    boxes.emplace_back(box.left, box.top, box.right - box.left, box.bottom - box.top);
  }
  return boxes;
}

cv::Mat SceneRenderer::Render(const EpisodeRecord& record, int frame, const Caption& caption) {
  cv::Mat image;
  Render(record, frame, caption, image);
  return image;
}

cv::Point2d SceneRenderer::PixelOf(Vec2 point) const {
  const Pixel pixel = impl_->map.ToPixel(point);
  return {pixel.x, pixel.y};
}

double SceneRenderer::pixels_per_metre() const { return impl_->map.scale(); }

}  // namespace hush
