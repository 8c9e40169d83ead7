#pragma once
// Forwards scene events to a callback on the GUI thread's call stack.
// Header-only and moc-free so every module panel can use it.
#include <functional>
#include <vector>

#include <vtkCallbackCommand.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "scene/Node.h"
#include "scene/Scene.h"

namespace hepatica {

class SceneObserver {
public:
  using Callback = std::function<void(unsigned long event, Node* node)>;

  SceneObserver(Scene* scene, Callback callback) : scene_(scene), callback_(std::move(callback)) {
    command_->SetClientData(this);
    command_->SetCallback(&SceneObserver::forward);
    if (!scene_) return;
    for (unsigned long e : {Scene::NodeAddedEvent, Scene::NodeAboutToBeRemovedEvent, Scene::NodeRemovedEvent,
                            Scene::NodeModifiedEvent, Scene::StartBatchProcessEvent,
                            Scene::EndBatchProcessEvent})
      tags_.push_back(scene_->AddObserver(e, command_));
  }
  ~SceneObserver() {
    if (scene_)
      for (unsigned long t : tags_) scene_->RemoveObserver(t);
  }
  SceneObserver(const SceneObserver&) = delete;
  SceneObserver& operator=(const SceneObserver&) = delete;

private:
  static void forward(vtkObject*, unsigned long event, void* self, void* callData) {
    auto* me = static_cast<SceneObserver*>(self);
    me->callback_(event, static_cast<Node*>(callData));
  }

  vtkSmartPointer<Scene> scene_;
  Callback callback_;
  vtkNew<vtkCallbackCommand> command_;
  std::vector<unsigned long> tags_;
};

} // namespace hepatica
