# Live mode: while the user moves a proxy's vertices (edit mode, grab), the
# object's mesh follows. A depsgraph_update_post handler looks at the
# sessions whose object has live mode on and whose proxy (object or mesh)
# the update touched; it runs an edit only when the proxy's positions really
# differ from those the mesh shows (so the handler's own write into the mesh,
# which triggers the next depsgraph update, does not run another edit).
#
# Throttle: after an update that took T seconds, the next one starts no
# sooner than T seconds after it finished, so Blender spends at most about
# half its time in edits and stays responsive. A change that arrives sooner
# is not dropped: a timer runs it when the wait is over (the last position of
# a drag always reaches the mesh).
import time

import bpy
from bpy.app.handlers import persistent

from . import engine, ui

HANDLER_NAME = "meshwave_live_update"


def live_filter(obj):
    """The panel's filter as edit() takes it (gains per band written to a file)."""
    return ui.resolve_filter(ui.filter_for(obj.meshwave))


def _wait_left(session, now):
    """Seconds until the throttle lets the session's next update start (<= 0: now)."""
    timing = session.last_timing
    if not timing:
        return 0.0
    return timing["finished"] + timing["total"] - now


def run_live(session, obj, proxy):
    """One live step for a session: an edit when its proxy moved and the
    throttle allows it; a deferred one when it must wait. Returns True when an
    edit ran. Errors are kept on the session for the panel (a handler cannot
    report) and printed once; they never propagate into Blender."""
    try:
        positions = session.proxy_in_object_space(obj, proxy)
        if session.last_proxy is not None and positions.shape == session.last_proxy.shape \
                and (positions == session.last_proxy).all():
            session.pending = False
            return False
        wait = _wait_left(session, time.perf_counter())
        if wait > 0:
            session.pending = True
            _schedule(wait)
            return False
        session.pending = False
        session.update(obj, proxy, live_filter(obj), engine.write_target(obj), frames=obj.meshwave.frames)
        session.live_error = ""
        return True
    except Exception as e:  # a handler must not raise into Blender's update loop
        message = engine.error_text(e)
        if getattr(session, "live_error", "") != message:
            print(f"meshwave live mode ({obj.name}): {message}")
        session.live_error = message
        session.pending = False
        return False


def _live_sessions():
    """(session, object, proxy) for every session whose object has live mode on."""
    for session in list(engine.SESSIONS.values()):
        obj = bpy.data.objects.get(session.object_name)
        proxy = bpy.data.objects.get(session.proxy_name)
        if obj is None or proxy is None or not obj.meshwave.live:
            continue
        yield session, obj, proxy


@persistent
def meshwave_live_update(scene, depsgraph):
    if not engine.SESSIONS:
        return
    touched = None
    for session, obj, proxy in _live_sessions():
        if touched is None:
            touched = {u.id.original.name_full for u in depsgraph.updates
                       if isinstance(u.id, (bpy.types.Object, bpy.types.Mesh))}
        if proxy.name_full in touched or proxy.data.name_full in touched or obj.name_full in touched:
            run_live(session, obj, proxy)


def _run_pending():
    """Timer: the deferred updates of changes the throttle held back."""
    again = None
    now = time.perf_counter()
    for session, obj, proxy in _live_sessions():
        if getattr(session, "pending", False):
            wait = _wait_left(session, now)
            if wait > 0:
                again = wait if again is None else min(again, wait)
            else:
                run_live(session, obj, proxy)
    return again  # None: the timer ends


def _schedule(wait):
    if not bpy.app.timers.is_registered(_run_pending):
        bpy.app.timers.register(_run_pending, first_interval=max(wait, 0.001))


@persistent
def meshwave_forget_sessions(*_args):
    """A file is loading: its objects are not the ones the sessions were made from."""
    engine.SESSIONS.clear()


def _ours(handler, name):
    return getattr(handler, "__name__", "") == name


def register():
    unregister()  # never twice (a reload of the add-on)
    bpy.app.handlers.depsgraph_update_post.append(meshwave_live_update)
    bpy.app.handlers.load_pre.append(meshwave_forget_sessions)


def unregister():
    """Removes every handler and the timer of this add-on (also those of an
    earlier copy of it, found by name, after a reload)."""
    for handlers, name in ((bpy.app.handlers.depsgraph_update_post, HANDLER_NAME),
                           (bpy.app.handlers.load_pre, "meshwave_forget_sessions")):
        for h in [h for h in handlers if _ours(h, name)]:
            handlers.remove(h)
    if bpy.app.timers.is_registered(_run_pending):
        bpy.app.timers.unregister(_run_pending)
