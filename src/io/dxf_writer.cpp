#include "io/dxf_writer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "text/number_text.h"

namespace holdfast::dxf {
namespace {

using Vec = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

// Group codes and values, one per line each (the DXF ASCII form).
class Groups {
 public:
  void Put(int code, std::string_view value) {
    text_ += std::to_string(code);
    text_ += '\n';
    text_ += value;
    text_ += '\n';
  }
  void Put(int code, const std::string& value) { Put(code, std::string_view(value)); }
  void Put(int code, const char* value) { Put(code, std::string_view(value)); }
  void Int(int code, long long value) { Put(code, std::to_string(value)); }
  // The shortest text that reads back as the same double; residues of rounding below 1e-12 mm
  // are written as 0 so that "-0" and "1e-17" never appear.
  void Real(int code, double value) {
    Put(code, text::Shortest(std::abs(value) < 1e-12 ? 0.0 : value));
  }
  void Hex(int code, unsigned handle) { Put(code, fmt_hex(handle)); }
  void Point(int code, const Vec& p) {
    Real(code, p.x());
    Real(code + 10, p.y());
    Real(code + 20, 0.0);
  }
  static std::string fmt_hex(unsigned handle) {
    static const char* const kDigits = "0123456789ABCDEF";
    std::string s;
    do {
      s.insert(s.begin(), kDigits[handle & 0xF]);
      handle >>= 4;
    } while (handle != 0);
    return s;
  }
  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// Handles, given out in order from 1.
class Handles {
 public:
  unsigned New() { return next_++; }
  [[nodiscard]] unsigned seed() const { return next_; }

 private:
  unsigned next_ = 1;
};

void Grow(Eigen::AlignedBox2d* box, const Vec& p) { box->extend(p); }

// The box of an arc from a0 to a0 + sweep (rad, signed) about c: its ends and the axis
// extremes it passes.
void GrowArc(Eigen::AlignedBox2d* box, const Vec& c, double r, double a0, double sweep) {
  const double lo = std::min(a0, a0 + sweep), hi = std::max(a0, a0 + sweep);
  box->extend(c + r * Vec(std::cos(lo), std::sin(lo)));
  box->extend(c + r * Vec(std::cos(hi), std::sin(hi)));
  for (int k = static_cast<int>(std::ceil(lo / (kPi / 2))); k * (kPi / 2) <= hi; ++k) {
    const double t = k * (kPi / 2);
    box->extend(c + r * Vec(std::cos(t), std::sin(t)));
  }
}

struct EntityHandles {
  unsigned own = 0;
  std::vector<unsigned> attribs;  // INSERT: one per attribute
  unsigned seqend = 0;
};

}  // namespace

void Entities::Line(const std::string& layer, const Vec& a, const Vec& b) {
  items_.push_back({Item::Kind::kLine, layer, {a, b}, {}, {}, {}, true});
  Grow(&box_, a);
  Grow(&box_, b);
}

void Entities::Circle(const std::string& layer, const Vec& centre, double radius) {
  items_.push_back({Item::Kind::kCircle, layer, {centre}, {radius}, {}, {}, true});
  box_.extend(centre - Vec(radius, radius));
  box_.extend(centre + Vec(radius, radius));
}

void Entities::Arc(const std::string& layer, const Vec& centre, double radius, double start_deg,
                   double end_deg) {
  items_.push_back({Item::Kind::kArc, layer, {centre}, {radius, start_deg, end_deg}, {}, {}, true});
  double sweep = std::fmod(end_deg - start_deg, 360.0);
  if (sweep <= 0.0) {
    sweep += 360.0;
  }
  GrowArc(&box_, centre, radius, start_deg * kPi / 180.0, sweep * kPi / 180.0);
}

void Entities::ClosedPolyline(const std::string& layer, const std::vector<Vec>& points,
                              const std::vector<double>& bulges) {
  if (bulges.size() != points.size()) {
    throw std::invalid_argument("dxf::Entities::ClosedPolyline: one bulge per point");
  }
  items_.push_back({Item::Kind::kPolyline, layer, points, bulges, {}, {}, true});
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec& a = points[i];
    const Vec& b = points[(i + 1) % points.size()];
    Grow(&box_, a);
    if (bulges[i] != 0.0 && a != b) {
      // The arc's centre and radius from its chord and bulge b = tan(sweep / 4).
      const double sweep = 4.0 * std::atan(bulges[i]);
      const Vec chord = b - a;
      const double d = chord.norm();
      const double r = d / (2.0 * std::abs(std::sin(sweep / 2.0)));
      const Vec left(-chord.y() / d, chord.x() / d);
      const Vec c =
          0.5 * (a + b) + left * (0.5 * d * (1.0 - bulges[i] * bulges[i]) / (2.0 * bulges[i]));
      GrowArc(&box_, c, r, std::atan2(a.y() - c.y(), a.x() - c.x()), sweep);
    }
  }
}

void Entities::Text(const std::string& layer, const Vec& at, double height,
                    const std::string& text) {
  items_.push_back({Item::Kind::kText, layer, {at}, {height}, text, {}, true});
  Grow(&box_, at);
  Grow(&box_, at + Vec(0.8 * height * static_cast<double>(text.size()), height));
}

void Entities::AttributeDefinition(const std::string& layer, const Vec& at, double height,
                                   const std::string& tag, bool visible) {
  items_.push_back({Item::Kind::kAttdef, layer, {at}, {height}, tag, {}, visible});
}

void Entities::Insert(const std::string& layer, const std::string& block, const Vec& at,
                      double angle_deg, const std::vector<Attribute>& attributes) {
  items_.push_back({Item::Kind::kInsert, layer, {at}, {angle_deg}, block, attributes, true});
}

Document::Document(std::vector<Layer> layers) : layers_(std::move(layers)) {
  if (std::none_of(layers_.begin(), layers_.end(), [](const Layer& l) { return l.name == "0"; })) {
    layers_.insert(layers_.begin(), Layer{"0", 7});
  }
}

Entities& Document::Block(const std::string& name) {
  for (auto& [n, e] : blocks_) {
    if (n == name) {
      throw std::invalid_argument("dxf::Document::Block: block '" + name + "' defined twice");
    }
  }
  return blocks_.emplace_back(name, Entities{}).second;
}

std::string Document::Write() const {
  Handles h;
  // Every handle first: tables, block records and layouts refer to each other both ways.
  const unsigned root = h.New(), groups = h.New(), layouts = h.New(), mlinestyles = h.New(),
                 plot_settings = h.New(), plot_styles = h.New(), normal_style = h.New(),
                 standard_mline = h.New(), model_layout = h.New(), paper_layout = h.New();
  enum Table { kVport, kLtype, kLayer, kStyle, kView, kUcs, kAppid, kDimstyle, kBlockRecord };
  unsigned table[9];
  for (unsigned& t : table) {
    t = h.New();
  }
  const unsigned vport = h.New(), style = h.New(), appid = h.New(), dimstyle = h.New();
  unsigned ltype[3];
  for (unsigned& l : ltype) {
    l = h.New();
  }
  std::vector<unsigned> layer(layers_.size());
  for (unsigned& l : layer) {
    l = h.New();
  }
  struct BlockHandles {
    unsigned record = 0, begin = 0, end = 0;
  };
  const BlockHandles model{h.New(), h.New(), h.New()}, paper{h.New(), h.New(), h.New()};
  std::vector<BlockHandles> block(blocks_.size());
  std::map<std::string, std::size_t> block_index;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    block[i] = {h.New(), h.New(), h.New()};
    block_index[blocks_[i].first] = i;
  }
  auto entity_handles = [&](const Entities& e) {
    std::vector<EntityHandles> out(e.items_.size());
    for (std::size_t i = 0; i < e.items_.size(); ++i) {
      out[i].own = h.New();
      if (e.items_[i].kind == Entities::Item::Kind::kInsert) {
        for (std::size_t k = 0; k < e.items_[i].attributes.size(); ++k) {
          out[i].attribs.push_back(h.New());
        }
        out[i].seqend = h.New();
      }
    }
    return out;
  };
  std::vector<std::vector<EntityHandles>> block_items;
  for (const auto& b : blocks_) {
    block_items.push_back(entity_handles(b.second));
  }
  const std::vector<EntityHandles> model_items = entity_handles(model_);

  // Extents: the model space's own entities and the blocks its INSERTs place (turned boxes).
  Eigen::AlignedBox2d extents = model_.box_;
  for (const Entities::Item& item : model_.items_) {
    if (item.kind != Entities::Item::Kind::kInsert) {
      continue;
    }
    const auto found = block_index.find(item.text);
    if (found == block_index.end()) {
      throw std::invalid_argument("dxf::Document: INSERT of unknown block '" + item.text + "'");
    }
    const Eigen::AlignedBox2d& b = blocks_[found->second].second.box_;
    if (b.isEmpty()) {
      continue;
    }
    const Eigen::Rotation2Dd turn(item.numbers[0] * kPi / 180.0);
    for (const Vec& corner :
         {b.min(), b.max(), Vec(b.min().x(), b.max().y()), Vec(b.max().x(), b.min().y())}) {
      extents.extend(item.points[0] + turn * corner);
    }
  }
  if (extents.isEmpty()) {
    extents = Eigen::AlignedBox2d(Vec::Zero(), Vec::Zero());
  }

  auto check_layer = [&](const std::string& name) {
    if (std::none_of(layers_.begin(), layers_.end(),
                     [&](const Layer& l) { return l.name == name; })) {
      throw std::invalid_argument("dxf::Document: entity on unknown layer '" + name + "'");
    }
  };

  Groups g;
  // HEADER.
  g.Put(0, "SECTION");
  g.Put(2, "HEADER");
  g.Put(9, "$ACADVER");
  g.Put(1, "AC1015");
  g.Put(9, "$DWGCODEPAGE");
  g.Put(3, "ANSI_1252");
  g.Put(9, "$INSBASE");
  g.Point(10, Vec::Zero());
  g.Put(9, "$EXTMIN");
  g.Point(10, extents.min());
  g.Put(9, "$EXTMAX");
  g.Point(10, extents.max());
  g.Put(9, "$LIMMIN");
  g.Real(10, extents.min().x());
  g.Real(20, extents.min().y());
  g.Put(9, "$LIMMAX");
  g.Real(10, extents.max().x());
  g.Real(20, extents.max().y());
  g.Put(9, "$INSUNITS");
  g.Int(70, 4);  // millimetres
  g.Put(9, "$MEASUREMENT");
  g.Int(70, 1);  // metric
  g.Put(9, "$LUNITS");
  g.Int(70, 2);  // decimal
  g.Put(9, "$HANDSEED");
  g.Hex(5, h.seed());
  g.Put(0, "ENDSEC");

  g.Put(0, "SECTION");
  g.Put(2, "CLASSES");
  g.Put(0, "ENDSEC");

  // TABLES.
  g.Put(0, "SECTION");
  g.Put(2, "TABLES");
  auto table_head = [&](const char* name, Table t, int count) {
    g.Put(0, "TABLE");
    g.Put(2, name);
    g.Hex(5, table[t]);
    g.Hex(330, 0);
    g.Put(100, "AcDbSymbolTable");
    g.Int(70, count);
  };
  auto record = [&](const char* type, unsigned handle, Table t, const char* subclass) {
    g.Put(0, type);
    g.Hex(type == std::string_view("DIMSTYLE") ? 105 : 5, handle);
    g.Hex(330, table[t]);
    g.Put(100, "AcDbSymbolTableRecord");
    g.Put(100, subclass);
  };
  table_head("VPORT", kVport, 1);
  record("VPORT", vport, kVport, "AcDbViewportTableRecord");
  g.Put(2, "*Active");
  g.Int(70, 0);
  g.Real(10, 0.0);
  g.Real(20, 0.0);
  g.Real(11, 1.0);
  g.Real(21, 1.0);
  g.Point(12, extents.center());  // view centre: the drawing's
  g.Real(40, std::max(1.0, 1.1 * extents.sizes().maxCoeff()));
  g.Real(41, 1.34);
  g.Put(0, "ENDTAB");

  table_head("LTYPE", kLtype, 3);
  const char* const kLtypes[] = {"ByBlock", "ByLayer", "Continuous"};
  for (int i = 0; i < 3; ++i) {
    record("LTYPE", ltype[i], kLtype, "AcDbLinetypeTableRecord");
    g.Put(2, kLtypes[i]);
    g.Int(70, 0);
    g.Put(3, i == 2 ? "Solid line" : "");
    g.Int(72, 65);
    g.Int(73, 0);
    g.Real(40, 0.0);
  }
  g.Put(0, "ENDTAB");

  table_head("LAYER", kLayer, static_cast<int>(layers_.size()));
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    record("LAYER", layer[i], kLayer, "AcDbLayerTableRecord");
    g.Put(2, layers_[i].name);
    g.Int(70, 0);
    g.Int(62, layers_[i].colour);
    g.Put(6, "Continuous");
    g.Int(370, -3);  // default line weight
    g.Hex(390, normal_style);
  }
  g.Put(0, "ENDTAB");

  table_head("STYLE", kStyle, 1);
  record("STYLE", style, kStyle, "AcDbTextStyleTableRecord");
  g.Put(2, "Standard");
  g.Int(70, 0);
  g.Real(40, 0.0);
  g.Real(41, 1.0);
  g.Real(50, 0.0);
  g.Int(71, 0);
  g.Real(42, 2.5);
  g.Put(3, "txt");
  g.Put(4, "");
  g.Put(0, "ENDTAB");

  table_head("VIEW", kView, 0);
  g.Put(0, "ENDTAB");
  table_head("UCS", kUcs, 0);
  g.Put(0, "ENDTAB");

  table_head("APPID", kAppid, 1);
  record("APPID", appid, kAppid, "AcDbRegAppTableRecord");
  g.Put(2, "ACAD");
  g.Int(70, 0);
  g.Put(0, "ENDTAB");

  table_head("DIMSTYLE", kDimstyle, 1);
  g.Put(100, "AcDbDimStyleTable");
  record("DIMSTYLE", dimstyle, kDimstyle, "AcDbDimStyleTableRecord");
  g.Put(2, "Standard");
  g.Int(70, 0);
  g.Put(0, "ENDTAB");

  table_head("BLOCK_RECORD", kBlockRecord, static_cast<int>(2 + blocks_.size()));
  auto block_record = [&](const BlockHandles& b, const std::string& name, unsigned layout) {
    record("BLOCK_RECORD", b.record, kBlockRecord, "AcDbBlockTableRecord");
    g.Put(2, name);
    g.Hex(340, layout);
  };
  block_record(model, "*Model_Space", model_layout);
  block_record(paper, "*Paper_Space", paper_layout);
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    block_record(block[i], blocks_[i].first, 0);
  }
  g.Put(0, "ENDTAB");
  g.Put(0, "ENDSEC");

  // Entities, owned by the block record of the space they are in.
  auto entity_head = [&](const char* type, unsigned handle, unsigned owner,
                         const std::string& layer_name, const char* subclass) {
    check_layer(layer_name);
    g.Put(0, type);
    g.Hex(5, handle);
    g.Hex(330, owner);
    g.Put(100, "AcDbEntity");
    g.Put(8, layer_name);
    g.Put(100, subclass);
  };
  auto write_entities = [&](const Entities& e, const std::vector<EntityHandles>& handles,
                            unsigned owner) {
    using Kind = Entities::Item::Kind;
    for (std::size_t i = 0; i < e.items_.size(); ++i) {
      const Entities::Item& it = e.items_[i];
      const unsigned own = handles[i].own;
      switch (it.kind) {
        case Kind::kLine:
          entity_head("LINE", own, owner, it.layer, "AcDbLine");
          g.Point(10, it.points[0]);
          g.Point(11, it.points[1]);
          break;
        case Kind::kCircle:
          entity_head("CIRCLE", own, owner, it.layer, "AcDbCircle");
          g.Point(10, it.points[0]);
          g.Real(40, it.numbers[0]);
          break;
        case Kind::kArc:
          entity_head("ARC", own, owner, it.layer, "AcDbCircle");
          g.Point(10, it.points[0]);
          g.Real(40, it.numbers[0]);
          g.Put(100, "AcDbArc");
          g.Real(50, it.numbers[1]);
          g.Real(51, it.numbers[2]);
          break;
        case Kind::kPolyline:
          entity_head("LWPOLYLINE", own, owner, it.layer, "AcDbPolyline");
          g.Int(90, static_cast<long long>(it.points.size()));
          g.Int(70, 1);  // closed
          for (std::size_t k = 0; k < it.points.size(); ++k) {
            g.Real(10, it.points[k].x());
            g.Real(20, it.points[k].y());
            if (it.numbers[k] != 0.0) {
              g.Real(42, it.numbers[k]);
            }
          }
          break;
        case Kind::kText:
          entity_head("TEXT", own, owner, it.layer, "AcDbText");
          g.Point(10, it.points[0]);
          g.Real(40, it.numbers[0]);
          g.Put(1, it.text);
          g.Put(100, "AcDbText");
          break;
        case Kind::kAttdef:
          entity_head("ATTDEF", own, owner, it.layer, "AcDbText");
          g.Point(10, it.points[0]);
          g.Real(40, it.numbers[0]);
          g.Put(1, "");
          g.Put(100, "AcDbAttributeDefinition");
          g.Put(3, it.text);  // the prompt: the tag
          g.Put(2, it.text);
          g.Int(70, it.visible ? 0 : 1);
          break;
        case Kind::kInsert: {
          const auto found = block_index.find(it.text);
          if (found == block_index.end()) {
            throw std::invalid_argument("dxf::Document: INSERT of unknown block '" + it.text + "'");
          }
          const Entities& def = blocks_[found->second].second;
          entity_head("INSERT", own, owner, it.layer, "AcDbBlockReference");
          if (!it.attributes.empty()) {
            g.Int(66, 1);  // attributes follow
          }
          g.Put(2, it.text);
          g.Point(10, it.points[0]);
          g.Real(50, it.numbers[0]);
          const Eigen::Rotation2Dd turn(it.numbers[0] * kPi / 180.0);
          for (std::size_t k = 0; k < it.attributes.size(); ++k) {
            const Attribute& a = it.attributes[k];
            // Where the definition puts it, turned and moved with the insert.
            const Entities::Item* attdef = nullptr;
            for (const Entities::Item& d : def.items_) {
              if (d.kind == Kind::kAttdef && d.text == a.tag) {
                attdef = &d;
              }
            }
            if (attdef == nullptr) {
              throw std::invalid_argument("dxf::Document: block '" + it.text +
                                          "' has no attribute '" + a.tag + "'");
            }
            entity_head("ATTRIB", handles[i].attribs[k], owner, attdef->layer, "AcDbText");
            g.Point(10, it.points[0] + turn * attdef->points[0]);
            g.Real(40, attdef->numbers[0]);
            g.Put(1, a.value);
            g.Real(50, it.numbers[0]);
            g.Put(100, "AcDbAttribute");
            g.Put(2, a.tag);
            g.Int(70, attdef->visible ? 0 : 1);
          }
          if (!it.attributes.empty()) {
            g.Put(0, "SEQEND");
            g.Hex(5, handles[i].seqend);
            g.Hex(330, owner);
            g.Put(100, "AcDbEntity");
            g.Put(8, it.layer);
          }
          break;
        }
      }
    }
  };

  // BLOCKS.
  g.Put(0, "SECTION");
  g.Put(2, "BLOCKS");
  auto block_section = [&](const BlockHandles& b, const std::string& name, const Entities* e,
                           const std::vector<EntityHandles>* handles) {
    g.Put(0, "BLOCK");
    g.Hex(5, b.begin);
    g.Hex(330, b.record);
    g.Put(100, "AcDbEntity");
    g.Put(8, "0");
    g.Put(100, "AcDbBlockBegin");
    g.Put(2, name);
    const bool attributes =
        e != nullptr && std::any_of(e->items_.begin(), e->items_.end(), [](const auto& it) {
          return it.kind == Entities::Item::Kind::kAttdef;
        });
    g.Int(70, attributes ? 2 : 0);
    g.Point(10, Vec::Zero());
    g.Put(3, name);
    g.Put(1, "");
    if (e != nullptr) {
      write_entities(*e, *handles, b.record);
    }
    g.Put(0, "ENDBLK");
    g.Hex(5, b.end);
    g.Hex(330, b.record);
    g.Put(100, "AcDbEntity");
    g.Put(8, "0");
    g.Put(100, "AcDbBlockEnd");
  };
  block_section(model, "*Model_Space", nullptr, nullptr);
  block_section(paper, "*Paper_Space", nullptr, nullptr);
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    block_section(block[i], blocks_[i].first, &blocks_[i].second, &block_items[i]);
  }
  g.Put(0, "ENDSEC");

  g.Put(0, "SECTION");
  g.Put(2, "ENTITIES");
  write_entities(model_, model_items, model.record);
  g.Put(0, "ENDSEC");

  // OBJECTS: the root dictionary and what it must name.
  g.Put(0, "SECTION");
  g.Put(2, "OBJECTS");
  auto dictionary = [&](unsigned handle, unsigned owner,
                        const std::vector<std::pair<const char*, unsigned>>& entries) {
    g.Put(0, "DICTIONARY");
    g.Hex(5, handle);
    g.Hex(330, owner);
    g.Put(100, "AcDbDictionary");
    g.Int(281, 1);
    for (const auto& [name, entry] : entries) {
      g.Put(3, name);
      g.Hex(350, entry);
    }
  };
  dictionary(root, 0,
             {{"ACAD_GROUP", groups},
              {"ACAD_LAYOUT", layouts},
              {"ACAD_MLINESTYLE", mlinestyles},
              {"ACAD_PLOTSETTINGS", plot_settings},
              {"ACAD_PLOTSTYLENAME", plot_styles}});
  dictionary(groups, root, {});
  dictionary(layouts, root, {{"Model", model_layout}, {"Layout1", paper_layout}});
  dictionary(mlinestyles, root, {{"Standard", standard_mline}});
  dictionary(plot_settings, root, {});
  g.Put(0, "ACDBDICTIONARYWDFLT");
  g.Hex(5, plot_styles);
  g.Hex(330, root);
  g.Put(100, "AcDbDictionary");
  g.Int(281, 1);
  g.Put(3, "Normal");
  g.Hex(350, normal_style);
  g.Put(100, "AcDbDictionaryWithDefault");
  g.Hex(340, normal_style);
  g.Put(0, "ACDBPLACEHOLDER");
  g.Hex(5, normal_style);
  g.Hex(330, plot_styles);
  g.Put(0, "MLINESTYLE");
  g.Hex(5, standard_mline);
  g.Hex(330, mlinestyles);
  g.Put(100, "AcDbMlineStyle");
  g.Put(2, "Standard");
  g.Int(70, 0);
  g.Put(3, "");
  g.Int(62, 256);
  g.Real(51, 90.0);
  g.Real(52, 90.0);
  g.Int(71, 2);
  g.Real(49, 0.5);
  g.Int(62, 256);
  g.Put(6, "BYLAYER");
  g.Real(49, -0.5);
  g.Int(62, 256);
  g.Put(6, "BYLAYER");
  auto layout = [&](unsigned handle, const char* name, int tab, unsigned record_handle) {
    g.Put(0, "LAYOUT");
    g.Hex(5, handle);
    g.Hex(330, layouts);
    g.Put(100, "AcDbPlotSettings");
    g.Put(1, "");
    g.Put(2, "none_device");
    g.Put(4, "ISO_A3_(420.00_x_297.00_MM)");
    g.Put(6, "");
    for (const int code : {40, 41, 42, 43}) {
      g.Real(code, 7.5);
    }
    g.Real(44, 420.0);
    g.Real(45, 297.0);
    for (const int code : {46, 47, 48, 49, 140, 141}) {
      g.Real(code, 0.0);
    }
    g.Real(142, 1.0);
    g.Real(143, 1.0);
    g.Int(70, tab == 0 ? 1024 : 0);
    g.Int(72, 1);  // mm
    g.Int(73, 1);
    g.Int(74, 5);
    g.Put(7, "");
    g.Int(75, 16);
    g.Real(147, 1.0);
    g.Real(148, 0.0);
    g.Real(149, 0.0);
    g.Put(100, "AcDbLayout");
    g.Put(1, name);
    g.Int(70, 1);
    g.Int(71, tab);
    g.Real(10, 0.0);
    g.Real(20, 0.0);
    g.Real(11, 420.0);
    g.Real(21, 297.0);
    g.Point(12, Vec::Zero());
    g.Point(14, extents.min());
    g.Point(15, extents.max());
    g.Real(146, 0.0);
    g.Point(13, Vec::Zero());
    g.Real(16, 1.0);
    g.Real(26, 0.0);
    g.Real(36, 0.0);
    g.Real(17, 0.0);
    g.Real(27, 1.0);
    g.Real(37, 0.0);
    g.Int(76, 1);
    g.Hex(330, record_handle);
  };
  layout(model_layout, "Model", 0, model.record);
  layout(paper_layout, "Layout1", 1, paper.record);
  g.Put(0, "ENDSEC");
  g.Put(0, "EOF");
  return g.text();
}

}  // namespace holdfast::dxf
