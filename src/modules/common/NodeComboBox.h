#pragma once
// A combo box of the scene's nodes of one class (VolumeNode, ModelNode, ...)
// that follows the scene: nodes added, removed and renamed. Header-only and
// moc-free; use QComboBox::currentIndexChanged and currentNode().
#include <functional>

#include <QComboBox>
#include <QSignalBlocker>

#include "common/SceneObserver.h"

namespace hepatica {

template <class T>
class NodeComboBox : public QComboBox {
public:
  NodeComboBox(Scene* scene, QWidget* parent = nullptr)
      : QComboBox(parent), scene_(scene),
        observer_(scene, [this](unsigned long e, Node* n) { onSceneEvent(e, n); }) {
    setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    setMinimumContentsLength(12);
    refill();
  }

  T* currentNode() const {
    if (!scene_) return nullptr;
    return T::SafeDownCast(scene_->nodeByID(currentData().toString().toStdString()));
  }
  void setCurrentNode(const Node* node) {
    int i = node ? findData(QString::fromStdString(node->id())) : -1;
    if (i >= 0) setCurrentIndex(i);
  }
  /// Lists only the nodes `accept` returns true for (re-checked when a node
  /// changes, e.g. its attributes); an empty function lists all.
  void setFilter(std::function<bool(const T*)> accept) {
    filter_ = std::move(accept);
    refill();
  }

private:
  void onSceneEvent(unsigned long event, Node* node) {
    if (event == Scene::StartBatchProcessEvent) batch_ = true;
    if (event == Scene::EndBatchProcessEvent) batch_ = false;
    if (batch_) return;
    bool relevant = !node || T::SafeDownCast(node);
    if (!relevant) return;
    if (event == Scene::NodeModifiedEvent && filter_) return refill();
    if (event == Scene::NodeModifiedEvent) {
      int i = findData(QString::fromStdString(node->id()));
      if (i >= 0) setItemText(i, QString::fromStdString(node->name()));
      return;
    }
    if (event != Scene::NodeAboutToBeRemovedEvent) refill(nullptr);
    else refill(node);
  }

  // Keeps the current node when it survives; emits currentIndexChanged only
  // when the selection really changes.
  void refill(Node* removing = nullptr) {
    QString current = currentData().toString();
    {
      QSignalBlocker block(this);
      clear();
      if (scene_)
        for (T* n : scene_->nodesOfType<T>())
          if (n != removing && (!filter_ || filter_(n))) addItem(QString::fromStdString(n->name()), QString::fromStdString(n->id()));
      int i = findData(current);
      setCurrentIndex(i >= 0 ? i : (count() > 0 ? count() - 1 : -1));
    }
    if (currentData().toString() != current) emit currentIndexChanged(currentIndex());
  }

  Scene* scene_;
  SceneObserver observer_;
  bool batch_ = false;
  std::function<bool(const T*)> filter_;
};

} // namespace hepatica
