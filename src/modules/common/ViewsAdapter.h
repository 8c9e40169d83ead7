#pragma once
// The few view-layout calls modules make (placement mode, placed points,
// jumping the slice views), behind one header: the module code stays the
// same whether or not the view layer is built yet, and a change of the
// ViewLayout API is fixed here once.
#include <functional>
#include <string>

#include <QMetaObject>
#include <QObject>
#include <QString>

#include "scene/ImageGeometry.h"
#include "shell/ModuleContext.h"

#if __has_include("views/ViewLayout.h")
#include "views/SliceCursor.h"
#include "views/ViewLayout.h"
#define HEPATICA_HAVE_VIEW_LAYOUT 1
#endif

namespace hepatica {
class MarkupsNode;
}

namespace hepatica::views {

inline bool available(ModuleContext* context) {
#ifdef HEPATICA_HAVE_VIEW_LAYOUT
  return context && context->views();
#else
  (void)context;
  return false;
#endif
}

/// Clicks in the views place points (true) or navigate (false).
inline void setPlacementMode(ModuleContext* context, bool on) {
#ifdef HEPATICA_HAVE_VIEW_LAYOUT
  if (available(context)) context->views()->setPlacementMode(on);
#else
  (void)context, (void)on;
#endif
}

/// Calls `callback(lps, viewName)` for each point placed in a view while
/// `receiver` lives. An invalid connection when there are no views.
inline QMetaObject::Connection onPointPlaced(ModuleContext* context, QObject* receiver,
                                             std::function<void(const Vec3&, const QString&)> callback) {
#ifdef HEPATICA_HAVE_VIEW_LAYOUT
  if (available(context))
    return QObject::connect(context->views(), &ViewLayout::pointPlaced, receiver,
                            [callback](const Vec3& lps, const QString& view) { callback(lps, view); });
#else
  (void)context, (void)receiver, (void)callback;
#endif
  return {};
}

/// Adds a way dragged control points follow the mouse in every view
/// (views/PointMover.h): return true when the mover placed the point itself,
/// false to leave it to the next mover or the view (the point goes where the
/// mouse is). Movers live as long as the views: check what they capture.
inline void addPointMover(ModuleContext* context,
                          std::function<bool(MarkupsNode*, int, const Vec3&, const std::string&)> mover) {
#ifdef HEPATICA_HAVE_VIEW_LAYOUT
  if (available(context)) context->views()->addPointMover(std::move(mover));
#else
  (void)context, (void)mover;
#endif
}

/// Moves the linked slice cursor (and so every slice view) to `lps`.
inline bool jumpTo(ModuleContext* context, const Vec3& lps) {
#ifdef HEPATICA_HAVE_VIEW_LAYOUT
  if (available(context) && context->views()->cursor()) {
    context->views()->cursor()->setPosition(lps);
    return true;
  }
#else
  (void)context, (void)lps;
#endif
  return false;
}

} // namespace hepatica::views
