#pragma once
// A list of the scene's nodes of one class that follows the scene (added,
// removed, renamed). Header-only and moc-free; use
// QListWidget::currentRowChanged and currentNode().
#include <QListWidget>
#include <QSignalBlocker>

#include "common/SceneObserver.h"

namespace hepatica {

template <class T>
class NodeListWidget : public QListWidget {
public:
  NodeListWidget(Scene* scene, QWidget* parent = nullptr)
      : QListWidget(parent), scene_(scene),
        observer_(scene, [this](unsigned long e, Node* n) { onSceneEvent(e, n); }) {
    setSelectionMode(QAbstractItemView::SingleSelection);
    refill();
  }

  T* currentNode() const {
    QListWidgetItem* item = currentItem();
    if (!item || !scene_) return nullptr;
    return T::SafeDownCast(scene_->nodeByID(item->data(Qt::UserRole).toString().toStdString()));
  }
  void setCurrentNode(const Node* node) {
    for (int i = 0; node && i < count(); ++i)
      if (item(i)->data(Qt::UserRole).toString().toStdString() == node->id()) setCurrentRow(i);
  }

private:
  void onSceneEvent(unsigned long event, Node* node) {
    if (event == Scene::StartBatchProcessEvent) batch_ = true;
    if (event == Scene::EndBatchProcessEvent) batch_ = false;
    if (batch_ || (node && !T::SafeDownCast(node))) return;
    if (event == Scene::NodeModifiedEvent) {
      for (int i = 0; i < count(); ++i)
        if (item(i)->data(Qt::UserRole).toString().toStdString() == node->id())
          item(i)->setText(QString::fromStdString(node->name()));
      return;
    }
    bool added = event == Scene::NodeAddedEvent;
    refill(event == Scene::NodeAboutToBeRemovedEvent ? node : nullptr);
    if (added && node) setCurrentNode(node); // a new node is what the user works on next
  }

  void refill(Node* removing = nullptr) {
    QString current = currentItem() ? currentItem()->data(Qt::UserRole).toString() : QString();
    {
      QSignalBlocker block(this);
      clear();
      if (scene_)
        for (T* n : scene_->nodesOfType<T>()) {
          if (n == removing) continue;
          auto* it = new QListWidgetItem(QString::fromStdString(n->name()), this);
          it->setData(Qt::UserRole, QString::fromStdString(n->id()));
        }
      int row = count() - 1;
      for (int i = 0; i < count(); ++i)
        if (item(i)->data(Qt::UserRole).toString() == current) row = i;
      setCurrentRow(row);
    }
    QString now = currentItem() ? currentItem()->data(Qt::UserRole).toString() : QString();
    if (now != current) emit currentRowChanged(currentRow());
  }

  Scene* scene_;
  SceneObserver observer_;
  bool batch_ = false;
};

} // namespace hepatica
