// In Chromium, before any page script (tests/web/test_xr_page.py): the window's animation
// frames on a clock of their own, every frame exactly one period after the last. IWER drives
// its emulated headset's frames from the window's, and draws them with WebGL on SwiftShader,
// whose frames come when the processor is free: on such a clock the page's frame counting is
// checked exactly, and a missed frame is made where the test asks for one.
//   window.testClock = {period_ms, frames, skipAt: Set of frame numbers after which one
//   period is lost (a frame the device missed)}
// performance.now() is the clock's time, as a device's frame times are its display's.
"use strict";

(function () {
  const period = Number(new URLSearchParams(location.search).get("period") || 1000 / 90);
  const clock = { period_ms: period, frames: 0, now: 1000, skipAt: new Set() };
  window.testClock = clock;
  performance.now = () => clock.now;
  let callbacks = [];
  let scheduled = false;
  let handle = 0;

  function frame() {
    scheduled = false;
    clock.frames += 1;
    clock.now += period * (clock.skipAt.has(clock.frames) ? 2 : 1);
    const due = callbacks;
    callbacks = [];
    for (const [, callback] of due) callback(clock.now);
  }

  window.requestAnimationFrame = (callback) => {
    handle += 1;
    callbacks.push([handle, callback]);
    if (!scheduled) {
      scheduled = true;
      setTimeout(frame, 0);
    }
    return handle;
  };
  window.cancelAnimationFrame = (cancelled) => {
    callbacks = callbacks.filter(([id]) => id !== cancelled);
  };
})();
