#include "scene/TransformNode.h"

#include <set>

#include <nlohmann/json.hpp>
#include <vtkObjectFactory.h>

#include "scene/DisplayableNode.h"

namespace hepatica {

vtkStandardNewMacro(TransformNode);

void TransformNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  Node::copyFrom(other);
  if (auto* o = TransformNode::SafeDownCast(const_cast<Node*>(&other))) setMatrixToParent(o->matrix_);
}

void TransformNode::setMatrixToParent(const vtkMatrix4x4* m) {
  if (!m) return;
  bool same = true;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) same &= m->GetElement(i, j) == matrix_->GetElement(i, j);
  if (same) return;
  matrix_->DeepCopy(m);
  Modified();
}

void TransformNode::matrixToWorld(vtkMatrix4x4* out) const {
  out->DeepCopy(matrix_);
  std::set<const TransformNode*> seen{this};  // guard against reference cycles
  for (const TransformNode* p = referenced<TransformNode>(role::Transform); p && !seen.count(p);
       p = p->referenced<TransformNode>(role::Transform)) {
    seen.insert(p);
    vtkMatrix4x4::Multiply4x4(p->matrix_, out, out);
  }
}

Vec3 transformPoint(const vtkMatrix4x4* m, const Vec3& p) {
  const double in[4] = {p[0], p[1], p[2], 1.0};
  double out[4];
  const_cast<vtkMatrix4x4*>(m)->MultiplyPoint(in, out);
  return {out[0], out[1], out[2]};
}

void nodeToWorld(const DisplayableNode* node, vtkMatrix4x4* out) {
  out->Identity();
  if (TransformNode* t = node ? node->parentTransform() : nullptr) t->matrixToWorld(out);
}

Vec3 worldPointToNode(const DisplayableNode* node, const Vec3& world) {
  if (!node || !node->parentTransform()) return world;
  vtkNew<vtkMatrix4x4> m;
  nodeToWorld(node, m);
  m->Invert();
  return transformPoint(m, world);
}

Vec3 nodePointToWorld(const DisplayableNode* node, const Vec3& local) {
  if (!node || !node->parentTransform()) return local;
  vtkNew<vtkMatrix4x4> m;
  nodeToWorld(node, m);
  return transformPoint(m, local);
}

void TransformNode::writeProperties(nlohmann::json& out) const {
  Node::writeProperties(out);
  std::vector<double> m(16);
  for (int i = 0; i < 16; ++i) m[i] = matrix_->GetElement(i / 4, i % 4);
  out["matrixToParent"] = m;
}

void TransformNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  Node::readProperties(in);
  auto m = in.value("matrixToParent", std::vector<double>{});
  if (m.size() == 16)
    for (int i = 0; i < 16; ++i) matrix_->SetElement(i / 4, i % 4, m[i]);
  Modified();
}

} // namespace hepatica
