// XML transfer functions through pugixml: 3D Slicer presets.xml (VolumeProperty by name), Inviwo .itf and
// Voreen .tfi (split keys become steps) (see tf_import.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <pugixml.hpp>

#include "core/error.hpp"
#include "tf/tf_import.hpp"

namespace vh::tf_detail {

namespace {

ImportedTf from_slicer_property(const TfSource& src, const std::string& format, const std::string& scalar_opacity,
                                const std::string& color_transfer, const std::string& gradient_opacity) {
    ImportedTf out;
    const auto o = counted_numbers(src, format, scalar_opacity, 2, "scalarOpacity");
    for (std::size_t i = 0; i < o.size(); i += 2) out.tf.opacity.push_back({o[i], o[i + 1]});
    if (!color_transfer.empty()) {
        const auto c = counted_numbers(src, format, color_transfer, 4, "colorTransfer");
        for (std::size_t i = 0; i < c.size(); i += 4) out.tf.color.push_back({c[i], {c[i + 1], c[i + 2], c[i + 3]}});
    }
    out.tf.data_space = true;  // Slicer's points are data values
    if (!gradient_opacity.empty()) {
        const auto g = counted_numbers(src, format, gradient_opacity, 2, "gradientOpacity");
        bool constant_one = true;
        for (std::size_t i = 1; i < g.size(); i += 2)
            if (g[i] != 1.0) constant_one = false;
        if (!constant_one) out.warnings.push_back("the gradient opacity is ignored (vishist's TFs are 1D)");
    }
    out.format = format;
    return out;
}

ImportedTf from_slicer_presets(const TfSource& src, const pugi::xml_node& root) {
    std::vector<pugi::xml_node> props;
    for (auto p : root.children("VolumeProperty")) props.push_back(p);
    const std::string kind = "Slicer presets.xml";
    if (props.empty()) src.fail(kind, "holds no <VolumeProperty> elements");
    pugi::xml_node chosen;
    std::string names;
    for (const auto& p : props) {
        names += (names.empty() ? "" : ", ") + std::string("'") + p.attribute("name").as_string() + "'";
        if (!src.preset.empty() && src.preset == p.attribute("name").as_string() && !chosen) chosen = p;
    }
    if (!src.preset.empty() && !chosen)
        src.fail(kind, "no VolumeProperty named '" + src.preset + "' (presets: " + names + ")");
    if (!chosen) chosen = props.front();
    const std::string format = kind + " preset '" + chosen.attribute("name").as_string() + "'";
    if (!chosen.attribute("scalarOpacity")) src.fail(format, "has no scalarOpacity attribute");
    ImportedTf out = from_slicer_property(src, format, chosen.attribute("scalarOpacity").as_string(),
                                          chosen.attribute("colorTransfer").as_string(),
                                          chosen.attribute("gradientOpacity").as_string());
    if (src.preset.empty() && props.size() > 1)
        out.warnings.push_back("the file holds " + std::to_string(props.size()) + " presets; read the first, " + format +
                               " (choose one with FILE#NAME)");
    return out;
}

double attr_number(const TfSource& src, const std::string& format, const pugi::xml_node& node, const char* name,
                   const std::string& where) {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a) src.fail(format, where + " has no '" + name + "' attribute");
    char* end = nullptr;
    const double v = std::strtod(a.value(), &end);
    if (end == a.value() || *end != '\0') src.fail(format, where + " '" + name + "' is '" + a.value() + "', not a number");
    return v;
}

ImportedTf from_inviwo(const TfSource& src, const pugi::xml_node& root) {
    const std::string format = "Inviwo transfer function (.itf)";
    ImportedTf out;
    pugi::xml_node points = root.child("dataPoints");
    const char* point_name = "point";
    if (!points) {
        points = root.child("Points");
        point_name = "Point";
    }
    if (!points) src.fail(format, "has no <dataPoints> or <Points> element");
    const pugi::xml_node type = root.child("type");
    const bool absolute = type && std::string(type.attribute("content").as_string()) == "1";
    int i = 0;
    for (auto p : points.children(point_name)) {
        const std::string w = "point " + std::to_string(i++);
        const pugi::xml_node pos = p.child("pos");
        const pugi::xml_node rgba = p.child("rgba");
        if (!pos || !rgba) src.fail(format, w + " lacks <pos> or <rgba>");
        const double x = pos.attribute("content") ? attr_number(src, format, pos, "content", w + " pos")
                                                  : attr_number(src, format, pos, "x", w + " pos");
        const double r = attr_number(src, format, rgba, "x", w + " rgba"), g = attr_number(src, format, rgba, "y", w + " rgba"),
                     b = attr_number(src, format, rgba, "z", w + " rgba"), a = attr_number(src, format, rgba, "w", w + " rgba");
        out.tf.opacity.push_back({x, a});
        out.tf.color.push_back({x, {r, g, b}});
    }
    if (out.tf.opacity.empty()) src.fail(format, "has no points");
    std::stable_sort(out.tf.opacity.begin(), out.tf.opacity.end(), [](auto& a, auto& b) { return a.x < b.x; });
    std::stable_sort(out.tf.color.begin(), out.tf.color.end(), [](auto& a, auto& b) { return a.x < b.x; });
    out.tf.data_space = absolute;
    const double mask_min = root.child("maskMin").attribute("content").as_double(0.0);
    const double mask_max = root.child("maskMax").attribute("content").as_double(1.0);
    if (mask_min != 0.0 || mask_max != 1.0) {
        // Outside the mask Inviwo's TF is transparent: steps to zero at both ends.
        std::vector<OpacityPoint> masked;
        const auto alpha_at = [&](double x) {
            const auto& p = out.tf.opacity;
            if (x <= p.front().x) return p.front().alpha;
            if (x >= p.back().x) return p.back().alpha;
            for (std::size_t k = 1; k < p.size(); ++k)
                if (x <= p[k].x)
                    return p[k].x == p[k - 1].x ? p[k].alpha
                                                : p[k - 1].alpha + (x - p[k - 1].x) / (p[k].x - p[k - 1].x) * (p[k].alpha - p[k - 1].alpha);
            return p.back().alpha;
        };
        masked.push_back({mask_min, 0.0});
        masked.push_back({mask_min, alpha_at(mask_min)});
        for (const auto& p : out.tf.opacity)
            if (p.x > mask_min && p.x < mask_max) masked.push_back(p);
        masked.push_back({mask_max, alpha_at(mask_max)});
        masked.push_back({mask_max, 0.0});
        out.tf.opacity = masked;
        out.warnings.push_back("the mask [" + std::to_string(mask_min) + ", " + std::to_string(mask_max) +
                               "] is applied as zero opacity outside it");
    }
    out.format = format;
    return out;
}

ImportedTf from_voreen(const TfSource& src, const pugi::xml_node& root) {
    const std::string format = "Voreen transfer function (.tfi)";
    pugi::xml_node tf = root.child("TransFuncIntensity");
    if (!tf) tf = root.find_child([](const pugi::xml_node& n) { return std::string(n.name()).rfind("TransFunc", 0) == 0; });
    if (!tf) src.fail(format, "has no <TransFuncIntensity> element");
    if (std::string(tf.name()) != "TransFuncIntensity")
        src.fail(format, "holds a " + std::string(tf.name()) + "; only 1D intensity TFs (TransFuncIntensity) are supported");
    const pugi::xml_node keys = tf.child("Keys");
    if (!keys) src.fail(format, "has no <Keys>");
    ImportedTf out;
    int i = 0;
    const auto channel = [&](const pugi::xml_node& c, const char* name, const std::string& w) {
        return attr_number(src, format, c, name, w) / 255.0;
    };
    for (auto key : keys.children("key")) {
        const std::string w = "key " + std::to_string(i++);
        const double x = attr_number(src, format, key.child("intensity"), "value", w + " intensity");
        const pugi::xml_node left = key.child("colorL");
        if (!left) src.fail(format, w + " has no colorL");
        const bool split = std::string(key.child("split").attribute("value").as_string("false")) == "true";
        const pugi::xml_node right = split ? key.child("colorR") : left;
        if (!right) src.fail(format, w + " is split but has no colorR");
        out.tf.opacity.push_back({x, channel(left, "a", w)});
        out.tf.color.push_back({x, {channel(left, "r", w), channel(left, "g", w), channel(left, "b", w)}});
        if (split) {  // a step: left colour up to x, right colour from x
            out.tf.opacity.push_back({x, channel(right, "a", w)});
            out.tf.color.push_back({x, {channel(right, "r", w), channel(right, "g", w), channel(right, "b", w)}});
        }
    }
    if (out.tf.opacity.empty()) src.fail(format, "has no keys");
    // Thresholds: Voreen's TF is transparent below 'lower' and above 'upper' (normalised).
    const pugi::xml_node lower = tf.child("lower"), upper = tf.child("upper");
    const pugi::xml_node threshold = tf.child("threshold");
    double lo = 0.0, hi = 1.0;
    if (lower) lo = lower.attribute("value").as_double(0.0);
    if (upper) hi = upper.attribute("value").as_double(1.0);
    if (threshold) lo = threshold.attribute("x").as_double(lo), hi = threshold.attribute("y").as_double(hi);
    if (lo > 0.0 || hi < 1.0) {
        std::vector<OpacityPoint> kept;
        for (const auto& p : out.tf.opacity)
            if (p.x >= lo && p.x <= hi) kept.push_back(p);
        kept.insert(kept.begin(), {{lo, 0.0}});
        kept.push_back({hi, 0.0});
        out.tf.opacity = kept;
        out.warnings.push_back("the thresholds [" + std::to_string(lo) + ", " + std::to_string(hi) +
                               "] are applied as zero opacity outside them");
    }
    const pugi::xml_node domain = tf.child("domain");
    if (domain) {
        const double d0 = domain.attribute("x").as_double(0.0), d1 = domain.attribute("y").as_double(1.0);
        if (d0 != 0.0 || d1 != 1.0) {  // keys are relative to the domain, given in data values
            for (auto& p : out.tf.opacity) p.x = d0 + p.x * (d1 - d0);
            for (auto& p : out.tf.color) p.x = d0 + p.x * (d1 - d0);
            out.tf.data_space = true;
        }
    }
    out.format = format;
    return out;
}

}  // namespace

ImportedTf import_xml_tf(const TfSource& src) {
    pugi::xml_document doc;
    const pugi::xml_parse_result ok = doc.load_buffer(src.text.data(), src.text.size());
    if (!ok) src.fail("XML", "is not well-formed XML (error near byte " + std::to_string(ok.offset) + ")");
    const pugi::xml_node root = doc.document_element();
    const std::string name = root.name();
    if (name == "MRML" || name == "VolumeProperties") return from_slicer_presets(src, root);
    if (name == "InviwoTreeData" || name == "InviwoWorkspace") return from_inviwo(src, root);
    if (name == "VoreenData") return from_voreen(src, root);
    if (name == "VolumeProperty") return from_slicer_presets(src, doc);
    src.fail("XML", "root element <" + name + "> is not a known TF format (supported XML: Slicer presets.xml <MRML>, "
                    "Inviwo .itf <InviwoTreeData>, Voreen .tfi <VoreenData>)");
}

}  // namespace vh::tf_detail
