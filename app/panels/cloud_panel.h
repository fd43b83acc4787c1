// Point clouds panel: LiDAR frames (.pcd) of a cloud dataset in a 3-D view, coloured by height,
// ring or intensity, with frame stepping. Clouds are read off the UI thread.
#pragma once
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/shell/icons.h"
#include "app/shell/panel.h"
#include "core/cloud/point_cloud.h"

namespace furrow::widgets {
class Viewport3D;
}

namespace furrow::app {

class CloudPanel : public Panel {
 public:
  CloudPanel();
  ~CloudPanel() override;
  std::string name() const override { return "Point clouds"; }
  const char* icon() const override { return ICON_CLOUD; }
  bool can_open(const io::Workspace&, const io::Dataset& d) const override { return d.kind == io::DatasetKind::CloudFrames; }
  void open_dataset(AppContext& context, size_t dataset_index) override;
  void step(AppContext& context, int delta) override;
  void draw(AppContext& context) override;

  enum class Colouring { Height, Ring, Intensity };

 private:
  struct Loaded {
    std::string path;
    cloud::PointCloud cloud;
    std::string error;
  };
  void request(AppContext& context);
  void rebuild_scene();
  void set_default_camera();

  int generation_ = -1;
  std::optional<size_t> dataset_;
  size_t current_ = 0;
  int colouring_ = 0;  // Colouring, as an int for the combo
  float point_size_px_ = 2.0f;
  std::future<Loaded> pending_;
  std::vector<std::future<Loaded>> abandoned_;  // superseded reads, reaped when done
  std::string requested_;
  std::optional<Loaded> shown_;
  std::unique_ptr<widgets::Viewport3D> view_;
};

}  // namespace furrow::app
