// Images panel: browse the images of the selected dataset (image sets, stereo pairs, masks).
#pragma once
#include <string>
#include <vector>

#include "app/shell/icons.h"
#include "app/shell/panel.h"

namespace furrow::app {

class ImagesPanel : public Panel {
 public:
  std::string name() const override { return "Images"; }
  const char* icon() const override { return ICON_PICTURE; }
  bool can_open(const io::Dataset& d) const override;
  void open_dataset(AppContext& context, size_t dataset_index) override;
  void step(AppContext& context, int delta) override;
  void draw(AppContext& context) override;

 private:
  int generation_ = -1;
  std::optional<size_t> dataset_;
  size_t current_ = 0;
};

}  // namespace furrow::app
