// Images panel: browse the images of a dataset (image sets, stereo pairs side by side, masks)
// with zoom, pan and the pixel inspector.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "app/shell/async_image.h"
#include "app/shell/icons.h"
#include "app/shell/panel.h"
#include "widgets/image_view.h"

namespace furrow::app {

class ImagesPanel : public Panel {
 public:
  ImagesPanel();
  std::string name() const override { return "Images"; }
  const char* icon() const override { return ICON_PICTURE; }
  bool can_open(const io::Workspace& workspace, const io::Dataset& d) const override;
  void open_dataset(AppContext& context, size_t dataset_index) override;
  void step(AppContext& context, int delta) override;
  void draw(AppContext& context) override;

 private:
  void request_current(AppContext& context);
  int generation_ = -1;
  std::optional<size_t> dataset_;
  size_t current_ = 0;
  bool scroll_to_current_ = false;
  AsyncImage left_loader_, right_loader_;
  std::unique_ptr<widgets::ImageView> left_view_, right_view_;
  std::string left_info_, right_info_;
};

}  // namespace furrow::app
