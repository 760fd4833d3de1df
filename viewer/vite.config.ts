// One self-contained IIFE (CSS inlined through `?inline` imports), written to
// $CS_VIEWER_OUT (the build tree's viewer/ folder) or dist/.
import { defineConfig } from "vite";

export default defineConfig({
  logLevel: "warn",
  build: {
    outDir: process.env.CS_VIEWER_OUT || "dist",
    emptyOutDir: false,
    target: "es2020",
    minify: true,
    reportCompressedSize: false,
    lib: {
      entry: "src/main.ts",
      formats: ["iife"],
      name: "counterswarmViewer",
      fileName: () => "counterswarm-viewer.js",
    },
  },
});
