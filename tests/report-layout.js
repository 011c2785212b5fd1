/* report-layout.js: measures a rendered report page (injected by tests/report-layout.sh
 * into a copy of index.html) and writes one line per finding into <pre id="layout">:
 * "page", "table", "figure" and "text" lines, with "FAIL" on each line that breaks a rule.
 * Rules: nothing pans sideways; a table wider than its box sits in a box that scrolls
 * (and, with 'wide' set, no table is wider than its box at all); every figure shows at
 * the same scale; every text colour reaches WCAG AA 4.5:1 on its background. */
window.addEventListener("load", function () {
  var wide = innerWidth >= 1000, out = [], de = document.documentElement;
  function line(ok, s) { out.push((ok ? "ok   " : "FAIL ") + s); }
  function rgba(c) {
    var m = c.match(/rgba?\(([^)]+)\)/), p = m ? m[1].split(/[ ,\/]+/).filter(Boolean).map(Number) : [0, 0, 0, 0];
    return { r: p[0], g: p[1], b: p[2], a: p.length > 3 ? p[3] : 1 };
  }
  function lum(c) { /* WCAG 2 relative luminance */
    function ch(v) { v /= 255; return v <= 0.03928 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); }
    return 0.2126 * ch(c.r) + 0.7152 * ch(c.g) + 0.0722 * ch(c.b);
  }
  function ratio(a, b) { var x = lum(a), y = lum(b); return (Math.max(x, y) + 0.05) / (Math.min(x, y) + 0.05); }
  function background(el) { /* the first opaque background behind 'el' */
    for (; el; el = el.parentElement) {
      var c = rgba(getComputedStyle(el).backgroundColor);
      if (c.a > 0.5) return c;
    }
    return { r: 255, g: 255, b: 255, a: 1 };
  }
  line(de.scrollWidth <= innerWidth, "page width " + innerWidth + " scrollWidth " + de.scrollWidth);
  Array.prototype.forEach.call(document.querySelectorAll("table"), function (t, i) {
    var box = t, scrolls = false;
    for (; box && box !== document.body; box = box.parentElement) {
      var ox = getComputedStyle(box).overflowX;
      if (ox === "auto" || ox === "scroll") { scrolls = true; break; }
    }
    if (!scrolls) box = t.parentElement;
    var over = t.scrollWidth > box.clientWidth + 1, right = box.getBoundingClientRect().right;
    var ok = (!over || (scrolls && !wide)) && right <= innerWidth + 0.5;
    var head = t.querySelector("th") ? t.querySelector("th").textContent.trim().slice(0, 24) : "";
    line(ok, "table " + i + " (" + head + ") scrollWidth " + t.scrollWidth + " box " + box.clientWidth +
         (scrolls ? " scrolls" : " does not scroll") + " right " + Math.round(right));
  });
  var scale = null;
  Array.prototype.forEach.call(document.querySelectorAll("figure img"), function (img) {
    var cs = getComputedStyle(img), w = img.getBoundingClientRect().width - parseFloat(cs.paddingLeft) -
            parseFloat(cs.paddingRight) - parseFloat(cs.borderLeftWidth) - parseFloat(cs.borderRightWidth);
    var s = w / img.naturalWidth;
    if (scale === null) scale = s;
    line(Math.abs(s - scale) < 0.005 && img.getBoundingClientRect().right <= innerWidth + 0.5,
         "figure " + img.getAttribute("src").slice(0, 40) + " shown " + Math.round(w) + " px of " + img.naturalWidth +
         " (scale " + s.toFixed(3) + ")");
  });
  var seen = {};
  Array.prototype.forEach.call(document.querySelectorAll("body *"), function (el) {
    var own = Array.prototype.some.call(el.childNodes, function (n) { return n.nodeType === 3 && n.textContent.trim(); });
    if (!own || el.closest("pre#layout")) return;
    var cs = getComputedStyle(el), fg = rgba(cs.color), bg = background(el), r = ratio(fg, bg);
    var key = cs.color + " on " + "rgb(" + bg.r + ", " + bg.g + ", " + bg.b + ")";
    if (seen[key]) return;
    seen[key] = 1;
    line(r >= 4.5, "text " + el.tagName.toLowerCase() + (el.className ? "." + el.className : "") + " " + key +
         " ratio " + r.toFixed(2));
  });
  var pre = document.createElement("pre");
  pre.id = "layout";
  pre.textContent = out.join("\n");
  document.body.appendChild(pre);
  if (window.parent !== window) /* measured inside a narrow frame: tell the page around it */
    window.parent.postMessage(pre.textContent, "*");
});
