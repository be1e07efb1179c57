// DXF R2000 through dxflib. dxflib writes through a DL_WriterA, which owns a file stream; the
// StringWriter below overrides its primitive group writers to collect the text in memory instead,
// so no temporary file is needed.
#include <dl_dxf.h>
#include <dl_writer_ascii.h>

#include <cstdio>
#include <cstring>
#include <iterator>
#include <sstream>

#include "cyclo/camgen/export.h"

namespace cyclo::camgen {
namespace {

class StringWriter : public DL_WriterA {
 public:
  StringWriter() : DL_WriterA("/dev/null", DL_Codes::AC1015) {}
  std::string str() const { return out_.str(); }

  void dxfReal(int gc, double value) const override {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10f", value);
    // Trim trailing zeros but keep one digit after the point, as DL_WriterA does.
    char* dot = std::strchr(buf, '.');
    if (dot) {
      char* end = buf + std::strlen(buf) - 1;
      while (end > dot + 1 && *end == '0') *end-- = '\0';
    }
    dxfString(gc, buf);
  }
  void dxfInt(int gc, int value) const override { code(gc) << value << "\n"; }
  void dxfHex(int gc, int value) const override {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%0X", static_cast<unsigned>(value));
    dxfString(gc, buf);
  }
  void dxfString(int gc, const char* value) const override { code(gc) << value << "\n"; }
  void dxfString(int gc, const std::string& value) const override { code(gc) << value << "\n"; }

 private:
  std::ostream& code(int gc) const { return out_ << (gc < 10 ? "  " : gc < 100 ? " " : "") << gc << "\n"; }
  mutable std::ostringstream out_;
};

void polyline(DL_Dxf& dxf, StringWriter& dw, const Polyline& l, const std::string& layer) {
  if (l.points.size() < 2) return;
  const DL_Attributes attr(layer, 256, -1, "BYLAYER", 1.0);
  dxf.writePolyline(dw, DL_PolylineData(static_cast<int>(l.points.size()), 0, 0, 1 /* closed */), attr);
  for (const Point2& p : l.points) dxf.writeVertex(dw, DL_VertexData(p.x, p.y, 0.0, 0.0));
  dxf.writePolylineEnd(dw);
}

}  // namespace

std::string dxf_r2000(const CamGeometry& g, const std::vector<std::string>& text_lines) {
  DL_Dxf dxf;
  StringWriter dw;
  dxf.writeHeader(dw);
  dw.dxfString(9, "$INSUNITS");
  dw.dxfInt(70, 4);  // millimetres
  dw.dxfString(9, "$MEASUREMENT");
  dw.dxfInt(70, 1);  // metric
  dw.sectionEnd();

  dw.sectionTables();
  dxf.writeVPort(dw);
  dw.tableLinetypes(3);
  dxf.writeLinetype(dw, DL_LinetypeData("BYBLOCK", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("BYLAYER", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("CONTINUOUS", "Solid line", 0, 0, 0.0));
  dw.tableEnd();
  struct Layer {
    const char* name;
    int colour;
  };
  const Layer layers[] = {{"0", 7},         {"OUTLINE", 7},      {"BORE", 7},         {"HOLES", 3},
                          {"NOTCH", 6},     {"GROOVE_INNER", 1}, {"GROOVE_OUTER", 1}, {"CENTRELINE", 5},
                          {"TEXT", 2}};
  dw.tableLayers(static_cast<int>(std::size(layers)));
  for (const Layer& l : layers) {
    dxf.writeLayer(dw, DL_LayerData(l.name, 0), DL_Attributes("", l.colour, 100, "CONTINUOUS", 1.0));
  }
  dw.tableEnd();
  dw.tableStyle(1);
  dxf.writeStyle(dw, DL_StyleData("Standard", 0, 0.0, 1.0, 0.0, 0, 2.5, "txt", ""));
  dw.tableEnd();
  dxf.writeView(dw);
  dxf.writeUcs(dw);
  dw.tableAppid(1);
  dxf.writeAppid(dw, "ACAD");
  dw.tableEnd();
  dxf.writeDimStyle(dw, 2.5, 0.625, 0.625, 0.625, 2.5);
  dxf.writeBlockRecord(dw);
  dw.tableEnd();
  dw.sectionEnd();

  dw.sectionBlocks();
  dxf.writeBlock(dw, DL_BlockData("*Model_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Model_Space");
  dxf.writeBlock(dw, DL_BlockData("*Paper_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Paper_Space");
  dxf.writeBlock(dw, DL_BlockData("*Paper_Space0", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Paper_Space0");
  dw.sectionEnd();

  dw.sectionEntities();
  polyline(dxf, dw, g.outline, "OUTLINE");
  polyline(dxf, dw, g.bore, "BORE");
  for (const auto& h : g.holes) polyline(dxf, dw, h, "HOLES");
  polyline(dxf, dw, g.notch, "NOTCH");
  polyline(dxf, dw, g.inner_wall, "GROOVE_INNER");
  polyline(dxf, dw, g.outer_wall, "GROOVE_OUTER");
  polyline(dxf, dw, g.centreline, "CENTRELINE");
  // Parameters beside the part, top down.
  const double height = 3.5, x = 0.5 * g.outer_diameter_mm + 10.0;
  double y = 0.5 * g.outer_diameter_mm - height;
  const DL_Attributes text_attr("TEXT", 256, -1, "BYLAYER", 1.0);
  for (const std::string& line : text_lines) {
    dxf.writeText(dw, DL_TextData(x, y, 0.0, x, y, 0.0, height, 1.0, 0, 0, 0, line, "Standard", 0.0), text_attr);
    y -= 1.6 * height;
  }
  dw.sectionEnd();

  dxf.writeObjects(dw);
  dxf.writeObjectsEnd(dw);
  dw.dxfEOF();
  return dw.str();
}

}  // namespace cyclo::camgen
