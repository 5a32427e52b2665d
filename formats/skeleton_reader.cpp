#include "skeleton_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/config.h>
#include <assimp/scene.h>

#include "bvh_scan.hpp"
#include "format_error.hpp"
#include "skeleton_analysis.hpp"
#include "skeleton_sampling.hpp"

namespace mimic {
namespace {

constexpr std::size_t kMaxNodes = 200000;  // assimp scene nodes walked; real rigs have a few hundred

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool looks_like_bvh(std::span<const std::uint8_t> bytes) {
    std::size_t i = 0;
    while (i < bytes.size() && std::isspace(bytes[i])) ++i;
    static constexpr std::string_view kHeader = "HIERARCHY";
    return bytes.size() - i >= kHeader.size() &&
           std::equal(kHeader.begin(), kHeader.end(), bytes.begin() + std::ptrdiff_t(i));
}

// Assimp's message on one line, without the placeholder name of its in-memory file.
std::string assimp_message(const char* raw) {
    std::string s = raw && *raw ? raw : "unknown error";
    const std::string magic = std::string(AI_MEMORYIO_MAGIC_FILENAME) + ".";
    for (std::size_t at; (at = s.find(magic)) != std::string::npos;) {
        std::size_t end = at + magic.size();
        while (end < s.size() && std::isalnum(static_cast<unsigned char>(s[end]))) ++end;
        if (end < s.size() && s[end] == ':') ++end;
        s.replace(at, end - at, "line ");
    }
    for (char& c : s)
        if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return "assimp: " + s;
}

// A joint after collapsing FBX pivot helpers: "Hips_$AssimpFbx$_Translation" -> ... -> "Hips".
struct SceneJoint {
    std::string name;
    int parent = -1;
    std::vector<ChainNode> chain;       // top-down
    Eigen::Matrix4d above = Eigen::Matrix4d::Identity();  // static world transform of the parent
    bool animated = false;
    bool subtree_animated = false;
    bool has_mesh = false;
    std::size_t children = 0;
};

class SceneReader {
public:
    SceneReader(const aiScene& scene, const std::string& name, const SkeletonReadOptions& options)
        : scene_(scene), name_(name), options_(options) {}

    SkeletonTake read(const BvhScan* bvh, const std::string& format) {
        pick_animation();
        map_channels();
        collect_joints();
        select_joints();
        timing(bvh);
        return build(bvh, format);
    }

private:
    [[noreturn]] void fail(const std::string& problem) const { throw FormatError(name_, problem); }

    void pick_animation() {
        if (!scene_.mRootNode) fail("not a skeleton take: no node hierarchy");
        if (scene_.mNumAnimations == 0 || !scene_.mAnimations)
            fail("not a skeleton take: no animation (" + std::to_string(scene_.mNumMeshes) + " meshes, no motion)");
        if (options_.animation >= scene_.mNumAnimations)
            fail("animation " + std::to_string(options_.animation) + " requested, the file has " +
                 std::to_string(scene_.mNumAnimations));
        anim_ = scene_.mAnimations[options_.animation];
        if (!anim_ || anim_->mNumChannels == 0 || !anim_->mChannels) fail("not a skeleton take: the animation has no channels");
        if (scene_.mNumAnimations > 1)
            warnings_.push_back("the file has " + std::to_string(scene_.mNumAnimations) + " animations; read number " +
                                std::to_string(options_.animation) + " '" + anim_->mName.C_Str() + "'");
    }

    void map_channels() {
        for (unsigned c = 0; c < anim_->mNumChannels; ++c) {
            const aiNodeAnim* ch = anim_->mChannels[c];
            if (!ch) fail("animation channel " + std::to_string(c) + " is missing");
            check_keys(*ch);
            if (!channels_.emplace(ch->mNodeName.C_Str(), ch).second)
                warnings_.push_back(std::string("second animation channel for node '") + ch->mNodeName.C_Str() + "' ignored");
        }
    }

    void check_keys(const aiNodeAnim& ch) const {
        const std::string who = std::string("channel '") + ch.mNodeName.C_Str() + "': ";
        if ((ch.mNumPositionKeys && !ch.mPositionKeys) || (ch.mNumRotationKeys && !ch.mRotationKeys) ||
            (ch.mNumScalingKeys && !ch.mScalingKeys))
            fail(who + "key count without keys");
        auto times_ok = [](const auto* keys, unsigned n) {
            for (unsigned k = 0; k < n; ++k)
                if (!std::isfinite(keys[k].mTime) || (k && keys[k].mTime < keys[k - 1].mTime)) return false;
            return true;
        };
        if (!times_ok(ch.mPositionKeys, ch.mNumPositionKeys) || !times_ok(ch.mRotationKeys, ch.mNumRotationKeys) ||
            !times_ok(ch.mScalingKeys, ch.mNumScalingKeys))
            fail(who + "key times not finite or not increasing");
        for (unsigned k = 0; k < ch.mNumPositionKeys; ++k) {
            const aiVector3D& v = ch.mPositionKeys[k].mValue;
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) fail(who + "position key not finite");
        }
        for (unsigned k = 0; k < ch.mNumScalingKeys; ++k) {
            const aiVector3D& v = ch.mScalingKeys[k].mValue;
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) fail(who + "scaling key not finite");
        }
        for (unsigned k = 0; k < ch.mNumRotationKeys; ++k) {
            const aiQuaternion& q = ch.mRotationKeys[k].mValue;
            const double n2 = double(q.w) * q.w + double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z;
            if (!std::isfinite(n2) || n2 < 1e-12) fail(who + "rotation key not a finite non-zero quaternion");
        }
    }

    // Depth-first walk of assimp's node tree (explicit stack), FBX pivot helpers folded into the
    // chain of the joint below them.
    void collect_joints() {
        struct Item {
            const aiNode* node;
            int parent;
            std::vector<ChainNode> pending;
            Eigen::Matrix4d above;
        };
        std::vector<Item> stack;
        std::set<const aiNode*> visited;
        stack.push_back({scene_.mRootNode, -1, {}, Eigen::Matrix4d::Identity()});
        while (!stack.empty()) {
            Item item = std::move(stack.back());
            stack.pop_back();
            const aiNode* node = item.node;
            if (!node) fail("assimp produced an empty node");
            if (!visited.insert(node).second) fail("assimp's node hierarchy is not a tree");
            if (visited.size() > kMaxNodes) fail("more than " + std::to_string(kMaxNodes) + " nodes");
            if (node->mNumChildren && !node->mChildren) fail("assimp node without its children");
            const std::string name = node->mName.C_Str();
            if (!to_eigen(node->mTransformation).allFinite()) fail("node '" + name + "' has a non-finite transform");
            const auto ch = channels_.find(name);
            item.pending.push_back({node, ch == channels_.end() ? nullptr : ch->second, decompose(to_eigen(node->mTransformation))});
            const std::size_t helper = name.find("$AssimpFbx$");
            if (helper != std::string::npos && node->mNumChildren == 1) {
                stack.push_back({node->mChildren[0], item.parent, std::move(item.pending), item.above});
                continue;
            }
            SceneJoint joint;
            joint.name = helper == std::string::npos ? name : name.substr(0, helper);
            while (helper != std::string::npos && !joint.name.empty() && joint.name.back() == '_') joint.name.pop_back();
            joint.parent = item.parent;
            joint.above = item.above;
            joint.has_mesh = node->mNumMeshes > 0;
            joint.children = node->mNumChildren;
            Eigen::Matrix4d world = item.above;
            for (const ChainNode& c : item.pending) {
                joint.animated = joint.animated || c.channel;
                world = world * to_eigen(c.node->mTransformation);
            }
            joint.chain = std::move(item.pending);
            joints_.push_back(std::move(joint));
            const int self = int(joints_.size()) - 1;
            for (unsigned c = node->mNumChildren; c-- > 0;) stack.push_back({node->mChildren[c], self, {}, world});
        }
        for (std::size_t j = joints_.size(); j-- > 0;) {
            SceneJoint& joint = joints_[j];
            joint.subtree_animated = joint.subtree_animated || joint.animated;
            if (joint.parent >= 0 && joint.subtree_animated) joints_[std::size_t(joint.parent)].subtree_animated = true;
        }
        if (joints_.empty() || !joints_[0].subtree_animated)
            fail("not a skeleton take: no animation channel names a node of the hierarchy");
    }

    // The skeleton: the subtree below the lowest node common to all animated nodes, keeping
    // branches with animation and the mesh-free leaves (end sites) of animated joints.
    void select_joints() {
        std::vector<std::vector<int>> children(joints_.size());
        for (std::size_t j = 1; j < joints_.size(); ++j) children[std::size_t(joints_[j].parent)].push_back(int(j));
        int top = 0;
        for (;;) {
            if (joints_[std::size_t(top)].animated) break;
            int only = -1, count = 0;
            for (int c : children[std::size_t(top)])
                if (joints_[std::size_t(c)].subtree_animated) only = c, ++count;
            if (count != 1) break;
            top = only;
        }
        std::vector<int> stack{top};
        std::vector<int> new_index(joints_.size(), -1);
        while (!stack.empty()) {
            const int j = stack.back();
            stack.pop_back();
            new_index[std::size_t(j)] = int(selected_.size());
            selected_.push_back(j);
            const auto& kids = children[std::size_t(j)];
            for (auto it = kids.rbegin(); it != kids.rend(); ++it) {
                const SceneJoint& c = joints_[std::size_t(*it)];
                const bool end_site = joints_[std::size_t(j)].animated && c.children == 0 && !c.has_mesh;
                if (c.subtree_animated || end_site) stack.push_back(*it);
            }
        }
        parents_.resize(selected_.size());
        for (std::size_t k = 0; k < selected_.size(); ++k)
            parents_[k] = k == 0 ? -1 : new_index[std::size_t(joints_[std::size_t(selected_[k])].parent)];
    }

    void timing(const BvhScan* bvh) {
        double tps = anim_->mTicksPerSecond;
        if (!(tps > 0.0) || !std::isfinite(tps)) {
            tps = 25.0;  // assimp's documented default when a format gives no rate
            warnings_.push_back("the animation gives no tick rate; assumed 25 ticks per second");
        }
        double first = INFINITY, last = -INFINITY;
        unsigned most = 0;
        const aiNodeAnim* densest = nullptr;
        for (unsigned c = 0; c < anim_->mNumChannels; ++c) {
            const aiNodeAnim* ch = anim_->mChannels[c];
            if (ch->mNumPositionKeys) {
                first = std::min(first, ch->mPositionKeys[0].mTime);
                last = std::max(last, ch->mPositionKeys[ch->mNumPositionKeys - 1].mTime);
            }
            if (ch->mNumRotationKeys) {
                first = std::min(first, ch->mRotationKeys[0].mTime);
                last = std::max(last, ch->mRotationKeys[ch->mNumRotationKeys - 1].mTime);
            }
            if (ch->mNumRotationKeys > most) most = ch->mNumRotationKeys, densest = ch;
        }
        if (bvh) {
            // BVH: one key per frame at ticks 0, 1, ..., frames - 1 on every animated channel.
            frames_ = bvh->frames;
            period_ticks_ = 1.0;
            rate_hz_ = rate_from_frame_time(bvh->frame_time_s);
            for (unsigned c = 0; c < anim_->mNumChannels; ++c) check_bvh_keys(*anim_->mChannels[c]);
            if (std::abs(tps * bvh->frame_time_s - 1.0) > 1e-5)
                warnings_.push_back("assimp's tick rate " + std::to_string(tps) + " differs from 1 / Frame Time");
            return;
        }
        // Other formats: ticks are frames when the tick rate is a frame rate; millisecond ticks
        // (glTF: 1000 per second) are resampled at the median key spacing of the densest channel.
        period_ticks_ = 1.0;
        if (tps > 240.0 && densest && most > 1) {
            std::vector<double> gaps;
            for (unsigned k = 1; k < most; ++k)
                gaps.push_back(densest->mRotationKeys[k].mTime - densest->mRotationKeys[k - 1].mTime);
            std::nth_element(gaps.begin(), gaps.begin() + std::ptrdiff_t(gaps.size() / 2), gaps.end());
            if (gaps[gaps.size() / 2] > 0.0) period_ticks_ = gaps[gaps.size() / 2];
        }
        rate_hz_ = rate_from_frame_time(period_ticks_ / tps);
        if (!(last >= first)) fail("zero frames: the animation has no keys");
        // FBX takes may start at a tick other than 0 (TimeSpanStart): sample from the first key.
        first_tick_ = first;
        const double steps = (last - first) / period_ticks_;
        if (!(steps < double(options_.max_samples))) fail("animation of " + std::to_string(steps) + " frames is too long");
        frames_ = std::size_t(std::floor(steps + 1e-6)) + 1;
    }

    void check_bvh_keys(const aiNodeAnim& ch) const {
        auto check = [&](const auto* keys, unsigned n, const char* what) {
            if (n != 1 && n != frames_)
                fail(std::string("joint '") + ch.mNodeName.C_Str() + "': assimp made " + std::to_string(n) + " " + what +
                     " keys for " + std::to_string(frames_) + " frames");
            for (unsigned k = 0; k < n; ++k)
                if (keys[k].mTime != double(k))
                    fail(std::string("joint '") + ch.mNodeName.C_Str() + "': " + what + " key " + std::to_string(k) +
                         " at tick " + std::to_string(keys[k].mTime));
        };
        check(ch.mPositionKeys, ch.mNumPositionKeys, "position");
        check(ch.mRotationKeys, ch.mNumRotationKeys, "rotation");
    }

    double units(double height_units, const std::string& format) {
        if (options_.to_metres > 0.0) {
            provenance_.source_units = "explicit";
            return options_.to_metres;
        }
        float fbx_unit_f = 0.0f;
        double fbx_unit = 0.0;
        if (format == "fbx" && scene_.mMetaData &&
            (scene_.mMetaData->Get("UnitScaleFactor", fbx_unit_f) || scene_.mMetaData->Get("UnitScaleFactor", fbx_unit))) {
            if (fbx_unit == 0.0) fbx_unit = fbx_unit_f;
            if (fbx_unit > 0.0 && std::isfinite(fbx_unit)) {
                // FBX GlobalSettings.UnitScaleFactor: centimetres per file unit.
                provenance_.source_units = fbx_unit == 1.0 ? "cm" : fbx_unit == 100.0 ? "m" : std::to_string(fbx_unit) + " cm";
                provenance_.metadata["units"] = "FBX UnitScaleFactor " + std::to_string(fbx_unit);
                return fbx_unit / 100.0;
            }
        }
        const UnitGuess guess = guess_units_from_height(height_units);
        provenance_.source_units = guess.units;
        provenance_.metadata["units_guess"] = guess.reason;
        warnings_.push_back(guess.reason);
        return guess.to_metres;
    }

    SkeletonTake build(const BvhScan* bvh, const std::string& format) {
        const std::size_t count = selected_.size();
        if (frames_ == 0) fail("zero frames");
        if (frames_ > options_.max_samples / count)
            fail(std::to_string(frames_) + " frames x " + std::to_string(count) + " joints is more than this reader accepts");
        std::vector<const SceneJoint*> scene(count);
        for (std::size_t k = 0; k < count; ++k) scene[k] = &joints_[std::size_t(selected_[k])];

        // The root's fixed placement in the scene is folded into its local transform. Uniform
        // scales are baked into the translations below them (SkeletonTake is rigid): a joint's
        // stored translation is the product of its ancestors' scales times its own.
        const RigidScale above = decompose(scene[0]->above);
        bool non_uniform = above.non_uniform;
        std::vector<double> scale_below(count);  // cumulative scale of each joint, reused per frame
        auto place = [&](std::size_t k, const RigidScale& chain, double to_metres, Eigen::Vector3d& t,
                         Eigen::Quaterniond& q) {
            const double parent_scale = k == 0 ? above.scale : scale_below[std::size_t(parents_[k])];
            t = parent_scale * chain.translation;
            q = chain.rotation;
            if (k == 0) t = above.translation + above.rotation * t, q = above.rotation * q;
            t *= to_metres;
            scale_below[k] = parent_scale * chain.scale;
            non_uniform = non_uniform || chain.non_uniform;
        };

        std::vector<SkeletonJoint> joints(count);
        for (std::size_t k = 0; k < count; ++k) {
            joints[k].name = scene[k]->name;
            joints[k].parent = parents_[k];
            joints[k].end_site = !scene[k]->animated;
            place(k, sample_chain(scene[k]->chain, std::numeric_limits<double>::quiet_NaN()), 1.0, joints[k].rest_offset, joints[k].rest_rotation);
        }
        if (bvh) attach_bvh_layout(*bvh, joints);
        const double height = rest_height(SkeletonTake(joints, rate_hz_, 0));
        const double to_metres = units(height, format);
        for (SkeletonJoint& j : joints) j.rest_offset *= to_metres;

        SkeletonTake take(std::move(joints), rate_hz_, frames_);
        Eigen::Vector3d t;
        Eigen::Quaterniond q;
        for (std::size_t f = 0; f < frames_; ++f) {
            const double tick = first_tick_ + double(f) * period_ticks_;
            for (std::size_t k = 0; k < count; ++k) {
                place(k, sample_chain(scene[k]->chain, tick), to_metres, t, q);
                take.set_local(f, k, t, q.normalized());
            }
        }
        if (non_uniform) warnings_.push_back("non-uniform scales in the skeleton replaced by their mean");

        provenance_.file = name_;
        provenance_.format = format;
        provenance_.to_metres = to_metres;
        provenance_.metadata["animation"] = anim_->mName.C_Str();
        provenance_.metadata["ticks_per_second"] = std::to_string(anim_->mTicksPerSecond);
        provenance_.metadata["first_tick"] = std::to_string(first_tick_);
        provenance_.metadata["rest_height_units"] = std::to_string(height);
        if (bvh) provenance_.metadata["frame_time_s"] = std::to_string(bvh->frame_time_s);
        take.provenance = std::move(provenance_);
        take.provenance.warnings.insert(take.provenance.warnings.end(), warnings_.begin(), warnings_.end());

        const TposeCheck tpose = detect_tpose_first_frame(take);
        take.tpose_first_frame = tpose.tpose;
        take.provenance.metadata["tpose_check"] = tpose.reason;
        if (tpose.tpose)
            take.provenance.warnings.push_back(tpose.reason + "; kept (drop_tpose_frame() removes it)");
        return take;
    }

    // Copies the channel order as written and checks that assimp's joints are the file's.
    void attach_bvh_layout(const BvhScan& bvh, std::vector<SkeletonJoint>& joints) const {
        if (bvh.joints.size() != joints.size())
            fail("assimp read " + std::to_string(joints.size()) + " joints, the file has " + std::to_string(bvh.joints.size()));
        for (std::size_t k = 0; k < joints.size(); ++k) {
            const BvhScanJoint& b = bvh.joints[k];
            if (b.name != joints[k].name || b.parent != joints[k].parent)
                fail("assimp's joint " + std::to_string(k) + " '" + joints[k].name + "' is not the file's '" + b.name + "'");
            for (const std::string& c : b.channels) joints[k].channels += (joints[k].channels.empty() ? "" : " ") + c;
            joints[k].end_site = b.end_site;
        }
    }

    const aiScene& scene_;
    const std::string& name_;
    SkeletonReadOptions options_;
    const aiAnimation* anim_ = nullptr;
    std::map<std::string, const aiNodeAnim*> channels_;
    std::vector<SceneJoint> joints_;
    std::vector<int> selected_;  // indices into joints_, parents first
    std::vector<int> parents_;
    std::size_t frames_ = 0;
    double period_ticks_ = 1.0;
    double first_tick_ = 0.0;
    double rate_hz_ = 0.0;
    Provenance provenance_;
    std::vector<std::string> warnings_;
};

SkeletonTake import(Assimp::Importer& importer, const aiScene* scene, const BvhScan* bvh, const std::string& name,
                    const std::string& format, const SkeletonReadOptions& options) {
    if (!scene) throw FormatError(name, assimp_message(importer.GetErrorString()));
    SkeletonTake take = SceneReader(*scene, name, options).read(bvh, format);
    if (bvh)
        take.provenance.warnings.insert(take.provenance.warnings.end(), bvh->warnings.begin(), bvh->warnings.end());
    return take;
}

void configure(Assimp::Importer& importer, const SkeletonReadOptions& options) {
    importer.SetPropertyInteger(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);  // BVH: no dummy bone mesh
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, options.fbx_preserve_pivots);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_MATERIALS, false);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
}

BvhScanLimits scan_limits(const SkeletonReadOptions& options) {
    BvhScanLimits limits;
    limits.max_samples = options.max_samples;
    return limits;
}

}  // namespace

SkeletonTake read_skeleton_bytes(std::span<const std::uint8_t> bytes, const std::string& hint, const std::string& name,
                                 const SkeletonReadOptions& options) {
    if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) bytes = bytes.subspan(3);  // UTF-8 BOM
    if (bytes.empty()) throw FormatError(name, "empty file");
    std::string format = lower(hint);
    if (format.size() > 15 || format.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789") != std::string::npos)
        throw FormatError(name, "bad format hint '" + hint + "'");
    std::optional<BvhScan> bvh;
    if (format == "bvh" || looks_like_bvh(bytes)) {
        format = "bvh";
        bvh = scan_bvh(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), name,
                       scan_limits(options));
    }
    try {
        Assimp::Importer importer;
        configure(importer, options);
        const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, format.c_str());
        return import(importer, scene, bvh ? &*bvh : nullptr, name, format, options);
    } catch (const FormatError&) {
        throw;
    } catch (const std::exception& e) {
        throw FormatError(name, assimp_message(e.what()));
    }
}

SkeletonTake read_skeleton(const std::string& path, const SkeletonReadOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw FormatError(path, "no such file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FormatError(path, "cannot open the file");
    const std::string extension = lower(std::filesystem::path(path).extension().string());
    std::vector<std::uint8_t> head(64);
    in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    if (head.empty()) throw FormatError(path, "empty file");
    const std::string format = extension.size() > 1 ? extension.substr(1) : "";

    if (format == "bvh" || looks_like_bvh(head)) {
        // BVH is read from memory so that the same bytes are pre-checked and then parsed.
        in.clear();
        in.seekg(0);
        std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        return read_skeleton_bytes(bytes, "bvh", path, options);
    }
    try {
        Assimp::Importer importer;
        configure(importer, options);
        const aiScene* scene = importer.ReadFile(path, 0);
        return import(importer, scene, nullptr, path, format, options);
    } catch (const FormatError&) {
        throw;
    } catch (const std::exception& e) {
        throw FormatError(path, assimp_message(e.what()));
    }
}

}  // namespace mimic
